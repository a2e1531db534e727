// Ground-truth metrics on scenes where the answer is computed by hand: a plane wall y = 0 seen
// from cameras on y = -d looking north (yaw 90 deg), whose footprint is 2 d tan(alpha/2) wide.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "saflip/sim/scoring/ground_truth.hpp"
#include "saflip/sim/world/scenes.hpp"

namespace saflip::sim {
namespace {

constexpr double kNorth = std::numbers::pi / 2.0;
constexpr double kDeg = std::numbers::pi / 180.0;

std::unique_ptr<World> wall_world(const TriangleMesh& extra = {}) {
  TriangleMesh m = make_plane_wall(PlaneWallParams{});
  if (extra.triangle_count() > 0) {
    m.append(extra);
  }
  std::string error;
  auto w = World::create(std::move(m), error);
  EXPECT_NE(w, nullptr) << error;
  return w;
}

core::ViewPose at(double x, double y, double z, double yaw = kNorth) {
  return {{x, y, z}, yaw};
}

TEST(ViewingDistance, GivenACameraFacingTheWallThenTheTrueDistanceIsThePerpendicular) {
  const auto w = wall_world();
  const CameraModel cam;
  // At 25 m height: the ground (z = 0) is farther than the wall, so the nearest point is the foot.
  EXPECT_NEAR(*true_viewing_distance(*w, cam, at(3, -20, 25), 100.0), 20.0, 1e-9);
  // Turned 30 deg: the perpendicular foot is still inside the 34.7 deg half-FOV.
  EXPECT_NEAR(*true_viewing_distance(*w, cam, at(3, -20, 25, kNorth + 30 * kDeg), 100.0), 20.0, 1e-9);
}

TEST(ViewingDistance, GivenACameraTurnedPastItsHalfFovThenTheNearestPointInViewIsOnTheImageEdge) {
  const auto w = wall_world();
  const CameraModel cam;
  // Turned 50 deg: the nearest visible point lies on the image edge, 50 - 34.7 deg off the normal.
  const double off = 50.0 * kDeg - 0.5 * cam.hfov_rad;
  EXPECT_NEAR(*true_viewing_distance(*w, cam, at(0, -20, 20, kNorth + 50 * kDeg), 100.0), 20.0 / std::cos(off), 1e-3);
}

TEST(ViewingDistance, GivenACameraFacingAwayThenNoSurfaceIsInView) {
  const auto w = wall_world();
  const CameraModel cam;
  EXPECT_FALSE(true_viewing_distance(*w, cam, at(0, -20, 60, -kNorth), 50.0).has_value());
}

TEST(ViewingDistance, GivenABenchedRoughWallThenTheRefinedSearchMatchesADenseRayGrid) {
  PitWallParams p;
  p.length_m = 60.0;
  std::string error;
  const auto w = World::create(make_pit_wall(p), error);
  ASSERT_NE(w, nullptr) << error;
  const CameraModel cam;
  for (const core::ViewPose& pose : {at(0, -15, 14), at(5, -12, 20, kNorth + 20 * kDeg),
                                     at(-8, -18, 26, kNorth - 25 * kDeg), at(3, -10, 8, kNorth + 40 * kDeg)}) {
    // Reference: the minimum over a dense 161 x 161 edge-inclusive grid.
    const CameraFrame f(cam, pose);
    double dense = 1e30;
    for (int i = 0; i < 161; ++i) {
      for (int j = 0; j < 161; ++j) {
        Ray r;
        r.origin_m = pose.p_map_m.cast<float>();
        r.direction = f.ray(grid_edge(i, 161), grid_edge(j, 161)).normalized().cast<float>();
        const RayHit h = w->cast(r);
        if (h.hit()) {
          dense = std::min(dense, static_cast<double>(h.distance));
        }
      }
    }
    const auto refined = true_viewing_distance(*w, cam, pose, 200.0);
    ASSERT_TRUE(refined.has_value());
    EXPECT_LT(*refined, dense + 0.02) << pose.p_map_m.transpose();
    EXPECT_GT(*refined, dense - 0.2) << pose.p_map_m.transpose();  // finer than the dense grid, never far off
  }
}

TEST(Overlap, GivenTwoImagesShiftedAlongTheWallThenOverlapIsOneMinusShiftOverFootprint) {
  const auto w = wall_world();
  const CameraModel cam;
  const double d = 20.0;
  const double width = 2.0 * d * std::tan(0.5 * cam.hfov_rad);
  // 0.2 W apart: gamma_H = 0.8. The 50-column grid resolves it exactly (cell centres avoid the edge).
  EXPECT_NEAR(*image_overlap(*w, cam, at(0, -d, 20), at(0.2 * width, -d, 20), 100.0, 50, 20), 0.8, 1e-12);
  EXPECT_NEAR(*image_overlap(*w, cam, at(0, -d, 20), at(-0.5 * width, -d, 20), 100.0, 50, 20), 0.5, 1e-12);
  EXPECT_NEAR(*image_overlap(*w, cam, at(0, -d, 20), at(1.1 * width, -d, 20), 100.0, 50, 20), 0.0, 1e-12);
}

TEST(Overlap, GivenTwoImagesShiftedVerticallyAndSidewaysThenTheFractionsMultiply) {
  const auto w = wall_world();
  const CameraModel cam;
  const double d = 20.0;
  const double width = 2.0 * d * std::tan(0.5 * cam.hfov_rad);
  const double height = 2.0 * d * std::tan(0.5 * cam.vfov_rad);
  EXPECT_NEAR(*image_overlap(*w, cam, at(0, -d, 20), at(0, -d, 20 + 0.3 * height), 100.0, 20, 40), 0.7, 1e-12);
  EXPECT_NEAR(*image_overlap(*w, cam, at(0, -d, 20), at(0.2 * width, -d, 20 + 0.3 * height), 100.0, 50, 40), 0.56,
              1e-12);
}

TEST(Overlap, GivenAFenceHidingHalfTheWallFromTheSecondCameraThenOnlyTheOtherHalfCounts) {
  // Fence y = -10 over x >= 0 facing -y. Camera b at (0, -20) sees the wall only at x < 0;
  // camera a at (0, -5) stands in front of the fence and sees x in [-3.5, 3.5] of the wall.
  TriangleMesh fence;
  fence.add_quad({0, -10, 0}, {50, -10, 0}, {50, -10, 40}, {0, -10, 40}, SurfaceKind::kFace);
  const auto w = wall_world(fence);
  const CameraModel cam;
  EXPECT_NEAR(*image_overlap(*w, cam, at(0, -5, 20), at(0, -20, 20), 100.0, 50, 10), 0.5, 1e-12);
}

TEST(Overlap, GivenTheSecondCameraBehindTheWallThenNothingIsVisibleFromIt) {
  const auto w = wall_world();
  const CameraModel cam;
  EXPECT_NEAR(*image_overlap(*w, cam, at(0, -20, 20), at(0, 20, 20, -kNorth), 100.0, 10, 10), 0.0, 1e-12);
  EXPECT_FALSE(image_overlap(*w, cam, at(0, -20, 60, -kNorth), at(0, -20, 20), 50.0, 10, 10).has_value());
}

TEST(Coverage, GivenOneImageOfARegionThenCoverageIsTheFootprintShareAndRangeLimitsIt) {
  const auto w = wall_world();
  const CameraModel cam;
  RegionOfInterest roi;
  roi.polygon_xy_m = {{-10, -1}, {10, -1}, {10, 1}, {-10, 1}};
  roi.z_min_m = 10.0;
  roi.z_max_m = 30.0;
  roi.kinds = {SurfaceKind::kFace};
  const auto samples = sample_roi_surface(w->mesh(), roi, 0.25, 1);
  // 20 m x 20 m at one sample per 0.0625 m^2.
  EXPECT_NEAR(static_cast<double>(samples.size()), 6400.0, 300.0);
  for (const auto& s : samples) {
    ASSERT_TRUE(roi.contains(s.p_map_m));
  }
  const core::ViewPose pose = at(0, -20, 20);
  const double half_h = 20.0 * std::tan(0.5 * cam.vfov_rad);  // 8.28 m; x is fully covered (13.9 m)
  EXPECT_NEAR(coverage(*w, cam, std::span(&pose, 1), samples, 30.0), 2.0 * half_h / 20.0, 0.02);
  // 1.5 d_view with d_view = 10 m: the wall is 20 m away, too far to count.
  EXPECT_EQ(coverage(*w, cam, std::span(&pose, 1), samples, 15.0), 0.0);
  EXPECT_TRUE(std::isnan(coverage(*w, cam, std::span(&pose, 1), {}, 30.0)));
}

TEST(Clearance, GivenAPathThatDipsTowardTheWallThenClearanceIsItsClosestApproachAndLengthIsExact) {
  const auto w = wall_world();
  const std::vector<Eigen::Vector3d> path = {{-10, -7, 20}, {0, -3, 20}, {10, -7, 20}, {10, -7, 25}};
  // The closest point of the V is its apex; the 0.25 m probe spacing lands on it.
  EXPECT_NEAR(min_clearance(*w, path), 3.0, 1e-6);
  EXPECT_NEAR(path_length(path), 2.0 * std::hypot(10.0, 4.0) + 5.0, 1e-12);
  EXPECT_EQ(path_length(std::span<const Eigen::Vector3d>{}), 0.0);
}

}  // namespace
}  // namespace saflip::sim
