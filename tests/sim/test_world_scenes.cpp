// Procedural worlds: the pit wall's bench geometry, recession, curvature and roughness, and the
// ctest scenes, checked by casting rays whose answers follow from the parameters by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "saflip/sim/world/scenes.hpp"
#include "saflip/sim/world/world.hpp"

namespace saflip::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::unique_ptr<World> make_world(TriangleMesh mesh) {
  std::string error;
  auto w = World::create(std::move(mesh), error);
  EXPECT_NE(w, nullptr) << error;
  return w;
}

PitWallParams smooth_wall() {
  PitWallParams p;
  p.roughness_m = 0.0;
  return p;
}

float horizontal_hit(const World& w, double x, double y, double z, const Eigen::Vector3d& dir) {
  Ray r;
  r.origin_m = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  r.direction = dir.cast<float>();
  return w.cast(r).distance;
}

TEST(PitWall, GivenDefaultsWhenValidatedThenTheyAreAHardRockPitAndTheMeshIsValid) {
  const PitWallParams p;
  EXPECT_EQ(p.bench_height_m, 12.0);
  EXPECT_EQ(p.face_angle_deg, 70.0);
  EXPECT_EQ(p.berm_width_m, 8.0);
  EXPECT_EQ(validate_pit_wall(p), "");
  const TriangleMesh m = make_pit_wall(p);
  std::string error;
  EXPECT_TRUE(m.validate(error)) << error;
  EXPECT_GT(m.triangle_count(), 1000U);
}

TEST(PitWall, GivenASmoothStraightWallWhenARayFliesAtMidBenchThenItHitsTheFaceAtTheToeOffset) {
  const PitWallParams p = smooth_wall();
  const auto w = make_world(make_pit_wall(p));
  const double run = 6.0 / std::tan(70.0 * kDeg);
  for (double x : {-50.0, 0.0, 33.0}) {
    EXPECT_NEAR(horizontal_hit(*w, x, -40.0, 6.0, {0, 1, 0}), 40.0 + run, 2e-3) << x;
  }
  // Second bench: toe at one face run plus a berm.
  const double u2 = 12.0 / std::tan(70.0 * kDeg) + 8.0 + run;
  EXPECT_NEAR(horizontal_hit(*w, 0.0, -40.0, 18.0, {0, 1, 0}), 40.0 + u2, 2e-3);
  EXPECT_NEAR(pit_face_u(p, 18.0), u2, 1e-9);
  EXPECT_NEAR(pit_face_u(p, 6.0), run, 1e-9);
}

TEST(PitWall, GivenASmoothWallWhenAFaceIsHitThenItsNormalLeansOutAtTheFaceAngle) {
  const auto w = make_world(make_pit_wall(smooth_wall()));
  Ray r;
  r.origin_m = {0.0F, -40.0F, 6.0F};
  r.direction = {0.0F, 1.0F, 0.0F};
  const RayHit h = w->cast(r);
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.normal.y(), -std::sin(70.0 * kDeg), 1e-4);
  EXPECT_NEAR(h.normal.z(), std::cos(70.0 * kDeg), 1e-4);
  EXPECT_EQ(w->mesh().kinds[h.triangle], SurfaceKind::kFace);
}

TEST(PitWall, GivenARayDownOntoABermThenItLandsAtTheBenchHeightOnAnUpwardBerm) {
  const PitWallParams p = smooth_wall();
  const auto w = make_world(make_pit_wall(p));
  const double berm_mid_u = 12.0 / std::tan(70.0 * kDeg) + 4.0;
  Ray r;
  r.origin_m = {5.0F, static_cast<float>(berm_mid_u), 60.0F};
  r.direction = {0.0F, 0.0F, -1.0F};
  const RayHit h = w->cast(r);
  ASSERT_TRUE(h.hit());
  EXPECT_NEAR(h.distance, 48.0, 1e-3);
  EXPECT_NEAR(h.normal.z(), 1.0, 1e-5);
  EXPECT_EQ(w->mesh().kinds[h.triangle], SurfaceKind::kBerm);
}

TEST(PitWall, GivenARecessionWhenTheFaceIsMeasuredThenItMovedBackByTheFieldAndNotOutsideIt) {
  const PitWallParams p = smooth_wall();
  Recession rec;  // 8 m at s = 0, raised cosine of half-width 100 m
  const auto before = make_world(make_pit_wall(p));
  const auto after = make_world(make_pit_wall(p, &rec));
  EXPECT_NEAR(recession_m(rec, p, 0.0, 0.0), 8.0, 1e-12);
  for (double s : {0.0, 50.0, -30.0}) {
    const double expected = recession_m(rec, p, s, 6.0);
    const double moved =
        horizontal_hit(*after, s, -40.0, 6.0, {0, 1, 0}) - horizontal_hit(*before, s, -40.0, 6.0, {0, 1, 0});
    // The mesh interpolates the field linearly between columns 2 m apart.
    EXPECT_NEAR(moved, expected, 0.02) << "s=" << s;
  }
  EXPECT_NEAR(recession_m(rec, p, 0.0, 6.0), 8.0 * (1.0 - 0.25 * 6.0 / 36.0), 1e-12);
  EXPECT_NEAR(horizontal_hit(*after, 110.0, -40.0, 6.0, {0, 1, 0}),
              horizontal_hit(*before, 110.0, -40.0, 6.0, {0, 1, 0}), 1e-4);
  // The pit floor stays where it was.
  Ray down;
  down.origin_m = {0.0F, -20.0F, 30.0F};
  down.direction = {0.0F, 0.0F, -1.0F};
  EXPECT_NEAR(after->cast(down).distance, 30.0, 1e-4);
}

TEST(PitWall, GivenCurvatureWhenRaysLeaveTheCentreOfThePlanCircleThenEveryFaceIsAtTheSameRange) {
  PitWallParams p = smooth_wall();
  p.curvature_per_m = 1.0 / 150.0;
  p.length_m = 200.0;
  const auto w = make_world(make_pit_wall(p));
  const double run = 6.0 / std::tan(70.0 * kDeg);
  for (double s : {-80.0, -20.0, 0.0, 45.0, 90.0}) {
    const Eigen::Vector3d dir = pit_wall_inward(p, s);
    // The mesh chord between columns sits inside the arc by at most r (1 - cos(d phi / 2)).
    EXPECT_NEAR(horizontal_hit(*w, 0.0, -150.0, 6.0, dir), 150.0 + run, 5e-3) << s;
    EXPECT_NEAR((pit_wall_point(p, s, 0.0, 0.0) - Eigen::Vector3d(0, -150, 0)).norm(), 150.0, 1e-9);
  }
}

TEST(PitWall, GivenRoughnessWhenTheFaceIsSampledThenItsDeviationHasRoughlyTheRequestedRmsAndIsSeeded) {
  PitWallParams p;
  p.roughness_m = 0.4;
  const auto w = make_world(make_pit_wall(p));
  double sum2 = 0.0;
  int n = 0;
  for (double s = -100.0; s <= 100.0; s += 1.7) {
    for (double z = 2.0; z <= 10.0; z += 2.0) {
      const double nominal = 40.0 + z / std::tan(70.0 * kDeg);
      const double dev =
          (static_cast<double>(horizontal_hit(*w, s, -40.0, z, {0, 1, 0})) - nominal) * std::sin(70.0 * kDeg);
      sum2 += dev * dev;
      ++n;
    }
  }
  const double rms = std::sqrt(sum2 / n);
  EXPECT_GT(rms, 0.2);
  EXPECT_LT(rms, 0.6);
  const TriangleMesh a = make_pit_wall(p);
  p.seed = 2;
  const TriangleMesh b = make_pit_wall(p);
  p.seed = 1;
  const TriangleMesh c = make_pit_wall(p);
  EXPECT_EQ(a.vertices_m, c.vertices_m);
  EXPECT_NE(a.vertices_m, b.vertices_m);
}

TEST(PitWall, GivenBadParametersWhenValidatedThenTheReasonNamesTheParameterAndNoMeshIsMade) {
  PitWallParams p;
  p.benches = 0;
  EXPECT_NE(validate_pit_wall(p).find("benches"), std::string::npos);
  EXPECT_EQ(make_pit_wall(p).triangle_count(), 0U);
  p = PitWallParams{};
  p.face_angle_deg = 90.0;
  EXPECT_NE(validate_pit_wall(p).find("face_angle_deg"), std::string::npos);
  p = PitWallParams{};
  p.resolution_m = -1.0;
  EXPECT_NE(validate_pit_wall(p).find("resolution_m"), std::string::npos);
}

TEST(PitWall, GivenAResolutionTooFineForTheWallThenItIsRefusedInsteadOfAllocated) {
  PitWallParams p;
  p.resolution_m = 0.001;
  EXPECT_NE(validate_pit_wall(p).find("resolution_m"), std::string::npos);
  EXPECT_EQ(make_pit_wall(p).triangle_count(), 0U);
}

TEST(Scenes, GivenBadPlaneWallOrBuildingParametersThenTheyAreRefusedWithTheReason) {
  PlaneWallParams w;
  EXPECT_EQ(validate_plane_wall(w), "");
  w.resolution_m = 0.0;
  EXPECT_NE(validate_plane_wall(w).find("resolution_m"), std::string::npos);
  EXPECT_EQ(make_plane_wall(w).triangle_count(), 0U);
  w = PlaneWallParams{};
  w.width_m = -5.0;
  EXPECT_NE(validate_plane_wall(w).find("width_m"), std::string::npos);
  w = PlaneWallParams{};
  w.gap_width_m = 500.0;
  EXPECT_NE(validate_plane_wall(w).find("gap_width_m"), std::string::npos);
  w = PlaneWallParams{};
  w.resolution_m = 0.01;
  EXPECT_NE(validate_plane_wall(w).find("4 million"), std::string::npos);
  BuildingParams b;
  EXPECT_EQ(validate_building(b), "");
  b.x_max_m = b.x_min_m;
  EXPECT_NE(validate_building(b).find("footprint"), std::string::npos);
  EXPECT_EQ(make_building(b).triangle_count(), 0U);
  b = BuildingParams{};
  b.height_m = std::nan("");
  EXPECT_NE(validate_building(b).find("height_m"), std::string::npos);
}

TEST(Scenes, GivenAPlaneWallWithAGapWhenRaysFlyThroughAndBesideItThenOnlyTheGapIsOpen) {
  PlaneWallParams p;
  p.gap_width_m = 20.0;
  p.gap_centre_x_m = 30.0;
  const auto w = make_world(make_plane_wall(p));
  EXPECT_NEAR(horizontal_hit(*w, 0.0, -20.0, 10.0, {0, 1, 0}), 20.0, 1e-4);
  EXPECT_NEAR(horizontal_hit(*w, 19.0, -20.0, 10.0, {0, 1, 0}), 20.0, 1e-4);
  EXPECT_FALSE(std::isfinite(horizontal_hit(*w, 30.0, -20.0, 10.0, {0, 1, 0})));
  EXPECT_NEAR(horizontal_hit(*w, 41.0, -20.0, 10.0, {0, 1, 0}), 20.0, 1e-4);
}

TEST(Scenes, GivenABuildingWhenQueriedOffItsCornerThenTheNearestPointIsTheVerticalEdge) {
  const BuildingParams p;  // [0, 40] x [0, 40], 30 m high
  const auto w = make_world(make_building(p));
  SurfacePoint sp;
  ASSERT_TRUE(w->nearest({43.0, -4.0, 10.0}, 100.0, sp));
  EXPECT_NEAR(sp.distance_m, 5.0, 1e-5);
  EXPECT_NEAR(sp.p_map_m.x(), 40.0, 1e-5);
  EXPECT_NEAR(sp.p_map_m.y(), 0.0, 1e-5);
  // Both faces at the corner look outward.
  EXPECT_NEAR(horizontal_hit(*w, 20.0, -25.0, 10.0, {0, 1, 0}), 25.0, 1e-4);
  EXPECT_NEAR(horizontal_hit(*w, 65.0, 20.0, 10.0, {-1, 0, 0}), 25.0, 1e-4);
  Ray r;
  r.origin_m = {20.0F, -25.0F, 10.0F};
  r.direction = {0.0F, 1.0F, 0.0F};
  EXPECT_NEAR(w->cast(r).normal.y(), -1.0, 1e-6);
}

}  // namespace
}  // namespace saflip::sim
