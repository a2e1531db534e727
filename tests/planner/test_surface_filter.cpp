// DESIGN 4.3: the surface of interest, and the scan processing that applies it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "saflip/core/horizon.hpp"
#include "saflip/core/surface_filter.hpp"
#include "scene.hpp"

namespace saflip {
namespace {

using core::FilterMode;
using core::FilterParams;
using core::ScanProcessor;
using core::ViewParams;
using core::ViewPose;
using Eigen::Vector3d;

constexpr double kDeg = std::numbers::pi / 180.0;

// A bench: floor z = 0 from x = -40 to the toe of the face, face x = 20 rising to z = 40.
test::Scene bench() {
  return test::join(test::plane_z(0.0F, -40.0F, 19.5F, -30.0F, 30.0F, 0.5F),
                    test::plane_x(20.0F, -30.0F, 30.0F, 0.0F, 40.0F, 0.5F));
}

struct Processed {
  ScanProcessor scan;
  core::OrganisedIndex index;
};

// Runs scan processing in map (identity transform) and indexes the surface of interest.
void process(Processed& p, const test::Scene& s, const ViewPose& vehicle, const FilterParams& f) {
  ASSERT_TRUE(p.scan.init(static_cast<std::uint32_t>(s.points.size())));
  ASSERT_TRUE(p.index.init(static_cast<std::uint32_t>(s.points.size()), s.rings));
  ASSERT_TRUE(p.scan.process(s.points, s.rings, s.columns, core::Transform::Identity(), vehicle, ViewParams{}, f));
  ASSERT_TRUE(p.index.rebuild(p.scan.surface_map(), s.rings, p.scan.surface_columns()));
}

TEST(SurfaceFilter, GivenVehicle10mAboveBenchFloor20mFromFace_WhenFilterNone_ThenNearestIsTheFloor) {
  const test::Scene s = bench();
  const ViewPose vehicle{Vector3d(0, 0, 10), 0.0};
  FilterParams f;
  f.mode = FilterMode::kNone;
  Processed p;
  process(p, s, vehicle, f);
  EXPECT_EQ(p.scan.kept_points(), p.scan.finite_points());
  const core::OrganisedSource src(p.index, p.scan.surface_map());
  const core::ViewStep step = core::view_step(src, vehicle, nullptr, core::SignRule::fixed_signs(1, 0), ViewParams{});
  ASSERT_EQ(step.status, core::StepStatus::kOk);
  EXPECT_NEAR(step.frame.p_nn_map_m.z(), 0.0, 1e-6);  // the floor straight below
  EXPECT_NEAR(step.frame.d_m, 10.0, 1e-6);
}

TEST(SurfaceFilter, GivenVehicle10mAboveBenchFloor20mFromFace_WhenFilterCone_ThenNearestIsOnTheFace) {
  const test::Scene s = bench();
  const ViewPose vehicle{Vector3d(0, 0, 10), 0.0};
  for (const double band_m : {0.0, 8.0}) {
    FilterParams f;  // cone, default margins
    f.ground_band_m = band_m;
    Processed p;
    process(p, s, vehicle, f);
    EXPECT_LT(p.scan.kept_points(), p.scan.finite_points());
    const core::OrganisedSource src(p.index, p.scan.surface_map());
    const core::ViewStep step = core::view_step(src, vehicle, nullptr, core::SignRule::fixed_signs(1, 0), ViewParams{});
    ASSERT_EQ(step.status, core::StepStatus::kOk) << band_m;
    EXPECT_NEAR(step.frame.p_nn_map_m.x(), 20.0, 1e-6) << band_m;  // on the face
    EXPECT_NEAR(step.frame.d_m, 20.0, 1e-6) << band_m;
    EXPECT_NEAR(step.d_insp_m, 0.0, 1e-6) << band_m;
  }
}

TEST(SurfaceFilter, GivenGroundBand_WhenProcessing_ThenPointsLowerThanTheBandAreRejected) {
  const test::Scene s = bench();
  const ViewPose vehicle{Vector3d(0, 0, 10), 0.0};
  FilterParams f;
  f.ground_band_m = 8.0;
  Processed p;
  process(p, s, vehicle, f);
  for (const Eigen::Vector3f& q : p.scan.surface_map()) {
    if (std::isfinite(q.x())) {
      EXPECT_GE(q.z(), 2.0F - 1e-5F);
    }
  }
}

TEST(SurfaceFilter, GivenVehicleFacingAway_WhenFilterCone_ThenTheStepSaysNoSurface) {
  const test::Scene s = bench();
  const ViewPose vehicle{Vector3d(0, 0, 10), std::numbers::pi};  // looking at -x, at nothing
  FilterParams f;
  f.ground_band_m = 8.0;  // the floor behind is under the band
  Processed p;
  process(p, s, vehicle, f);
  EXPECT_EQ(p.scan.kept_points(), 0U);
  const core::OrganisedSource src(p.index, p.scan.surface_map());
  core::Horizon h;
  EXPECT_EQ(core::plan_horizon(src, vehicle, core::SignRule::fixed_signs(1, 0), ViewParams{}, h),
            core::StepStatus::kNoSurface);
}

TEST(SurfaceFilter, GivenPointsAroundTheCone_WhenTesting_ThenOnlyThoseInsideAngleAndRangeAreKept) {
  const ViewParams v;
  FilterParams f;
  f.range_min_m = 1.0;
  f.range_max_m = 50.0;
  const core::SurfaceFilter sf = core::SurfaceFilter::from(f, v);
  const Eigen::Vector2f h(1.0F, 0.0F);
  auto at = [](double range, double az_deg, double el_deg) {
    return Eigen::Vector3f(static_cast<float>(range * std::cos(el_deg * kDeg) * std::cos(az_deg * kDeg)),
                           static_cast<float>(range * std::cos(el_deg * kDeg) * std::sin(az_deg * kDeg)),
                           static_cast<float>(range * std::sin(el_deg * kDeg)));
  };
  const double half_h = 69.4 / 2 + 5;  // 39.7 deg
  const double half_v = 45.0 / 2 + 5;  // 27.5 deg
  EXPECT_TRUE(sf.keep(at(20, 0, 0), h));
  EXPECT_TRUE(sf.keep(at(20, half_h - 0.5, 0), h));
  EXPECT_TRUE(sf.keep(at(20, -(half_h - 0.5), 0), h));
  EXPECT_FALSE(sf.keep(at(20, half_h + 0.5, 0), h));
  EXPECT_FALSE(sf.keep(at(20, 180, 0), h));
  EXPECT_TRUE(sf.keep(at(20, 0, half_v - 0.5), h));
  EXPECT_FALSE(sf.keep(at(20, 0, half_v + 0.5), h));
  EXPECT_FALSE(sf.keep(at(20, 0, -(half_v + 0.5)), h));
  EXPECT_FALSE(sf.keep(at(0.5, 0, 0), h));
  EXPECT_FALSE(sf.keep(at(51, 0, 0), h));
  EXPECT_TRUE(sf.keep(at(49, 0, 0), h));
}

// Columns of a ring 20 m around the vehicle, one per azimuth (degrees, heading 0 = +x, left +).
test::Scene ring_of_columns(const std::vector<double>& az_deg) {
  test::Scene s;
  s.rings = 1;
  for (const double a : az_deg) {
    s.points.emplace_back(static_cast<float>(20.0 * std::cos(a * kDeg)), static_cast<float>(20.0 * std::sin(a * kDeg)),
                          0.0F);
    ++s.columns;
  }
  return s;
}

TEST(ScanProcessor, GivenATravelSide_WhenProcessing_ThenTheConeReachesAheadToItsBoundOnThatSideOnly) {
  const std::vector<double> az = {-100, -85, -60, -38, 0, 38, 60, 85, 100, 180};
  const test::Scene s = ring_of_columns(az);
  const ViewPose vehicle{Vector3d::Zero(), 0.0};
  auto kept = [&](int side, const FilterParams& f) {
    ScanProcessor p;
    EXPECT_TRUE(p.init(static_cast<std::uint32_t>(s.points.size())));
    EXPECT_TRUE(p.process(s.points, s.rings, s.columns, core::Transform::Identity(), vehicle, ViewParams{}, f, side));
    std::vector<double> out;
    for (std::uint32_t c = 0; c < p.surface_columns(); ++c) {
      const Eigen::Vector3f q = p.surface_map()[c];
      out.push_back(std::round(std::atan2(q.y(), q.x()) / kDeg));
    }
    return out;
  };
  const FilterParams f;  // the camera's cone is +-39.7 deg; ahead_rad 90 deg
  EXPECT_EQ(kept(0, f), (std::vector<double>{-38, 0, 38}));
  EXPECT_EQ(kept(1, f), (std::vector<double>{-38, 0, 38, 60, 85}));  // sweeping toward the camera's left
  EXPECT_EQ(kept(-1, f), (std::vector<double>{-85, -60, -38, 0, 38}));
  FilterParams off = f;
  off.ahead_rad = 0.0;
  EXPECT_EQ(kept(1, off), (std::vector<double>{-38, 0, 38}));
}

TEST(ScanProcessor, GivenAFloorBesideTheVehicleOnItsTravelSide_WhenProcessing_ThenItIsNotSurfaceNorReportedInTheImage) {
  // A floor 3 m below, only 60-88 deg to the left, 8-15 m out: inside the cone widened ahead but
  // more than floor_min_below_m below the vehicle, and outside the camera's own cone.
  test::Scene s;
  s.rings = 10;
  for (double a = 60.0; a <= 88.0; a += 2.0) {
    for (int r = 0; r < 10; ++r) {
      const double range = 8.0 + 0.7 * r;
      s.points.emplace_back(static_cast<float>(range * std::cos(a * kDeg)),
                            static_cast<float>(range * std::sin(a * kDeg)), -3.0F);
    }
    ++s.columns;
  }
  ScanProcessor p;
  ASSERT_TRUE(p.init(static_cast<std::uint32_t>(s.points.size())));
  ASSERT_TRUE(p.process(s.points, s.rings, s.columns, core::Transform::Identity(), ViewPose{Vector3d::Zero(), 0.0},
                        ViewParams{}, FilterParams{}, 1));
  EXPECT_EQ(p.kept_points(), 0U);
  EXPECT_TRUE(std::isnan(p.near_floor_top_z_m()));
  EXPECT_TRUE(std::isnan(p.view_floor_top_z_m()));
}

TEST(ScanProcessor, GivenSensorFramePointsAndATransform_WhenProcessing_ThenKeptPointsAreInMapAndRejectsAreNaN) {
  // Sensor 2 m up, yawed 90 deg left: sensor +x is map +y.
  const core::Transform T_map_sensor =
      core::make_transform(Vector3d(0, 0, 2), Eigen::Quaterniond(Eigen::AngleAxisd(90 * kDeg, Vector3d::UnitZ())));
  const float nan = std::nanf("");
  const std::vector<Eigen::Vector3f> sensor = {
      {20, 0, 0},       // -> map (0, 20, 2): in front of a vehicle facing +y
      {-20, 0, 0},      // -> map (0, -20, 2): behind
      {nan, nan, nan},  // no return
      {0, -20, 0},      // -> map (20, 0, 2): to the right
  };
  ScanProcessor scan;
  ASSERT_TRUE(scan.init(4));
  const ViewPose vehicle{Vector3d(0, 0, 2), 90 * kDeg};
  ASSERT_TRUE(scan.process(sensor, 2, 2, T_map_sensor, vehicle, ViewParams{}, FilterParams{}));
  // Column 0 keeps its first point; column 1 keeps nothing and is left out.
  const auto surf = scan.surface_map();
  ASSERT_EQ(scan.surface_columns(), 1U);
  ASSERT_EQ(surf.size(), 2U);
  EXPECT_TRUE(surf[0].isApprox(Eigen::Vector3f(0, 20, 2), 1e-5F)) << surf[0].transpose();
  EXPECT_TRUE(std::isnan(surf[1].x()));
  EXPECT_EQ(scan.finite_points(), 3U);
  EXPECT_EQ(scan.kept_points(), 1U);
  // With no filter every finite point is kept, transformed.
  FilterParams none;
  none.mode = FilterMode::kNone;
  ASSERT_TRUE(scan.process(sensor, 2, 2, T_map_sensor, vehicle, ViewParams{}, none));
  ASSERT_EQ(scan.surface_map().size(), 4U);
  EXPECT_TRUE(scan.surface_map()[1].isApprox(Eigen::Vector3f(0, -20, 2), 1e-5F));
  EXPECT_TRUE(scan.surface_map()[3].isApprox(Eigen::Vector3f(20, 0, 2), 1e-5F));
  EXPECT_TRUE(std::isnan(scan.surface_map()[2].x()));
  EXPECT_EQ(scan.kept_points(), 3U);
}

TEST(SensorFrameSource, GivenAnIndexInTheSensorFrame_WhenAskedInMap_ThenAnswersAreInMap) {
  const core::Transform T_map_sensor =
      core::make_transform(Vector3d(5, -3, 2), Eigen::Quaterniond(Eigen::AngleAxisd(30 * kDeg, Vector3d::UnitZ())));
  const test::Scene sensor = test::plane_x(10.0F, -5.0F, 5.0F, -2.0F, 2.0F, 0.5F);
  const test::IndexedScene indexed(sensor);
  const core::SensorFrameSource src(indexed.source(), T_map_sensor);
  // The sensor-frame point (10, 0, 0) in map:
  const Eigen::Vector3f foot_map = (T_map_sensor * Vector3d(10, 0, 0)).cast<float>();
  const Eigen::Vector3f q_map = (T_map_sensor * Vector3d(7, 0, 0)).cast<float>();
  Eigen::Vector3f p;
  ASSERT_TRUE(src.nearest(q_map, p));
  EXPECT_TRUE(p.isApprox(foot_map, 1e-5F)) << p.transpose();
  EXPECT_TRUE(src.any_within(q_map, 3.01F));
  EXPECT_FALSE(src.any_within(q_map, 2.99F));
}

TEST(ScanProcessor, GivenColumnsWithoutKeptPoints_WhenProcessing_ThenOnlyKeptColumnsRemainInOrder) {
  // 3 rings x 4 columns; columns 1 and 3 are behind the vehicle.
  std::vector<Eigen::Vector3f> pts;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 3; ++r) {
      const float x = (c % 2 == 0 ? 20.0F : -20.0F);
      pts.emplace_back(x, static_cast<float>(c), static_cast<float>(r));
    }
  }
  ScanProcessor scan;
  ASSERT_TRUE(scan.init(12));
  ASSERT_TRUE(scan.process(pts, 3, 4, core::Transform::Identity(), ViewPose{}, ViewParams{}, FilterParams{}));
  ASSERT_EQ(scan.surface_columns(), 2U);
  ASSERT_EQ(scan.surface_map().size(), 6U);
  EXPECT_EQ(scan.surface_map()[0], pts[0]);
  EXPECT_EQ(scan.surface_map()[2], pts[2]);
  EXPECT_EQ(scan.surface_map()[3], pts[6]);  // column 2 follows column 0
  EXPECT_EQ(scan.surface_map()[5], pts[8]);
  EXPECT_EQ(scan.kept_points(), 6U);
}

TEST(ScanProcessor, GivenScanLargerThanCapacityOrWrongLayout_WhenProcessing_ThenRefusedAndCounted) {
  ScanProcessor scan;
  ASSERT_TRUE(scan.init(4));
  const std::vector<Eigen::Vector3f> five(5, Eigen::Vector3f(1, 0, 0));
  EXPECT_FALSE(scan.process(five, 1, 5, core::Transform::Identity(), ViewPose{}, ViewParams{}, FilterParams{}));
  EXPECT_FALSE(scan.process(std::span(five).first(4), 3, 1, core::Transform::Identity(), ViewPose{}, ViewParams{},
                            FilterParams{}));
  EXPECT_EQ(scan.refused_scans(), 2U);
  EXPECT_TRUE(scan.surface_map().empty());
  EXPECT_FALSE(ScanProcessor{}.init(0));
}

// Floor rejection (issue 14 section 1): from 3 m above the bench floor the cone holds the floor
// from about 6 m out, far nearer than the face 20 m away.
TEST(SurfaceFilter, GivenVehicleLowOverTheBenchFloor_WhenFloorRejectionIsOn_ThenTheFloorIsDroppedAndTheFaceIsNearest) {
  const test::Scene s = bench();
  const ViewPose vehicle{Vector3d(0, 0, 3), 0.0};
  for (const bool on : {false, true}) {
    FilterParams f;
    if (!on) {
      f.floor_slope_max_rad = 0.0;
    }
    Processed p;
    process(p, s, vehicle, f);
    const core::OrganisedSource src(p.index, p.scan.surface_map());
    const core::ViewStep step = core::view_step(src, vehicle, nullptr, core::SignRule::fixed_signs(1, 0), ViewParams{});
    ASSERT_EQ(step.status, core::StepStatus::kOk);
    if (on) {
      EXPECT_GT(p.scan.floor_points(), 100U);
      EXPECT_NEAR(step.frame.p_nn_map_m.x(), 20.0, 1e-6);  // on the face
      EXPECT_NEAR(step.frame.d_m, 20.0, 1e-6);
      for (const Eigen::Vector3f& q : p.scan.surface_map()) {
        if (std::isfinite(q.x())) {
          EXPECT_TRUE(q.x() > 19.0F || q.z() > 1.0F) << q.transpose();  // floor points only within 1 m of the vehicle
        }
      }
    } else {
      EXPECT_EQ(p.scan.floor_points(), 0U);
      EXPECT_NEAR(step.frame.p_nn_map_m.z(), 0.0, 1e-6);  // the floor
      EXPECT_LT(step.frame.d_m, 7.0);
    }
  }
}

// A floor whose nearest point lies within a metre of d_view - the berm right behind a bench crest
// the vehicle holds d_view to: it is no nearer than the face in the image, so it does not set the
// mission's floor bound (near_floor_top_z_m), only holds one (view_floor_top_z_m).
TEST(ScanProcessor, GivenAFloorJustInsideDView_WhenProcessing_ThenItIsReportedWithinDViewButNotAsNear) {
  const test::Scene strip = test::plane_z(0.0F, 19.2F, 30.0F, -30.0F, 30.0F, 0.5F);
  const ViewPose vehicle{Vector3d(0, 0, 3), 0.0};  // nearest floor point sqrt(19.2^2 + 3^2) = 19.43 m
  Processed p;
  process(p, strip, vehicle, FilterParams{});
  EXPECT_GT(p.scan.floor_points(), 100U);
  EXPECT_TRUE(std::isnan(p.scan.near_floor_top_z_m()));
  EXPECT_NEAR(p.scan.view_floor_top_z_m(), 0.0F, 1e-6F);
}

TEST(ScanProcessor, GivenAFloorInsideDView_WhenProcessing_ThenItsTopIsReportedAndNoneWhenAllFloorIsFarther) {
  const test::Scene s = bench();
  const ViewPose vehicle{Vector3d(0, 0, 3), 0.0};
  Processed p;
  process(p, s, vehicle, FilterParams{});
  EXPECT_NEAR(p.scan.near_floor_top_z_m(), 0.0F, 1e-6F);
  EXPECT_NEAR(p.scan.view_floor_top_z_m(), 0.0F, 1e-6F);
  // The same scan with a 2 m viewing distance: every floor point is farther than that.
  ViewParams near;
  near.d_view_m = 2.0;
  ASSERT_TRUE(p.scan.process(s.points, s.rings, s.columns, core::Transform::Identity(), vehicle, near, FilterParams{}));
  EXPECT_GT(p.scan.floor_points(), 100U);
  EXPECT_TRUE(std::isnan(p.scan.near_floor_top_z_m()));
  EXPECT_TRUE(std::isnan(p.scan.view_floor_top_z_m()));
  // Floor rejection off: nothing is floor.
  FilterParams off;
  off.floor_slope_max_rad = 0.0;
  ASSERT_TRUE(p.scan.process(s.points, s.rings, s.columns, core::Transform::Identity(), vehicle, ViewParams{}, off));
  EXPECT_TRUE(std::isnan(p.scan.near_floor_top_z_m()));
}

// A face of any angle the family has (55-80 deg), seen from above its toe, keeps every point:
// the scan column crosses it at least as steeply as the face itself.
TEST(SurfaceFilter, GivenFacesFrom55To80Degrees_WhenFloorRejectionIsOn_ThenNoFacePointIsDropped) {
  for (const double angle_deg : {55.0, 65.0, 80.0}) {
    test::Scene face;
    const double cot = 1.0 / std::tan(angle_deg * kDeg);
    for (float y = -30.0F; y <= 30.0F; y += 0.5F) {
      std::uint32_t rings = 0;
      for (float z = -12.0F; z <= 20.0F; z += 0.5F) {
        face.points.emplace_back(static_cast<float>(20.0 + z * cot), y, z);
        ++rings;
      }
      face.rings = rings;
      ++face.columns;
    }
    const ViewPose vehicle{Vector3d(0, 0, 6), 0.0};
    Processed p;
    process(p, face, vehicle, FilterParams{});
    EXPECT_GT(p.scan.kept_points(), 100U) << angle_deg;
    EXPECT_EQ(p.scan.floor_points(), 0U) << angle_deg;
  }
}

}  // namespace
}  // namespace saflip
