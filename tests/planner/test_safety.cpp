// DESIGN 4.5: safety refuses a horizon and says why; it never edits one.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include "saflip/core/safety.hpp"
#include "scene.hpp"

namespace saflip {
namespace {

using core::SafetyParams;
using core::VetoReason;
using core::ViewPose;
using Eigen::Vector3d;

const test::IndexedScene& wall() {
  static const test::IndexedScene s(test::plane_x(20.0F, -50.0F, 50.0F, -10.0F, 10.0F, 0.5F));
  return s;
}

std::array<ViewPose, 3> refs_along_wall(double x) {
  return {ViewPose{Vector3d(x, 5, 0), 0.0}, ViewPose{Vector3d(x, 10, 0), 0.0}, ViewPose{Vector3d(x, 15, 0), 0.0}};
}

TEST(Safety, GivenReferencesAtViewDistance_WhenChecking_ThenAccepted) {
  const auto refs = refs_along_wall(0.0);
  const core::SafetyVerdict v = core::check_horizon(refs, ViewPose{}, wall().source(), SafetyParams{});
  EXPECT_TRUE(v.accepted()) << core::to_string(v.reason);
}

TEST(Safety, GivenAReferenceInsideClearance_WhenChecking_ThenClearanceVetoNamesTheStep) {
  auto refs = refs_along_wall(0.0);
  refs[2].p_map_m.x() = 16.0;  // 4 m from the wall, clearance is 5 m; step 1 -> 2 is 17 m, so allow it
  SafetyParams s;
  s.step_max_m = 30.0;
  const core::SafetyVerdict v = core::check_horizon(refs, ViewPose{}, wall().source(), s);
  EXPECT_EQ(v.reason, VetoReason::kClearance);
  EXPECT_EQ(v.step, 2U);
  EXPECT_DOUBLE_EQ(v.value, 5.0);
  EXPECT_STREQ(core::to_string(v.reason), "scan point closer than clearance_min");
}

TEST(Safety, GivenClearanceExactlyAtTheLimit_WhenChecking_ThenPointAtTheRadiusCounts) {
  const std::array<ViewPose, 1> refs{ViewPose{Vector3d(15.0, 0, 0), 0.0}};
  const core::SafetyVerdict v =
      core::check_horizon(refs, ViewPose{Vector3d(12, 0, 0), 0}, wall().source(), SafetyParams{});
  EXPECT_EQ(v.reason, VetoReason::kClearance);  // distance 5.0 <= clearance 5.0
}

TEST(Safety, GivenALongStep_WhenChecking_ThenStepVetoWithTheLength) {
  auto refs = refs_along_wall(0.0);
  refs[1].p_map_m.y() = 40.0;  // 35 m from ref 0
  const core::SafetyVerdict v =
      core::check_horizon(refs, ViewPose{Vector3d(0, 0, 0), 0}, wall().source(), SafetyParams{});
  EXPECT_EQ(v.reason, VetoReason::kStepTooLong);
  EXPECT_EQ(v.step, 1U);
  EXPECT_NEAR(v.value, 35.0, 1e-9);
}

// step_max is the limit itself: a step of exactly step_max passes, a little more is refused.
TEST(Safety, GivenStepsJustEitherSideOfStepMax_WhenChecking_ThenOnlyTheLongerIsRefused) {
  const SafetyParams s;  // step_max 15 m
  const std::array<ViewPose, 1> at_limit{ViewPose{Vector3d(0, s.step_max_m, 0), 0.0}};
  EXPECT_TRUE(core::check_horizon(at_limit, ViewPose{}, wall().source(), s).accepted());
  const std::array<ViewPose, 1> beyond{ViewPose{Vector3d(0, s.step_max_m + 0.5, 0), 0.0}};
  const core::SafetyVerdict v = core::check_horizon(beyond, ViewPose{}, wall().source(), s);
  EXPECT_EQ(v.reason, VetoReason::kStepTooLong);
  EXPECT_NEAR(v.value, s.step_max_m + 0.5, 1e-9);
}

TEST(Safety, GivenFirstStepFromTheVehicleTooLong_WhenChecking_ThenStepZeroIsRefused) {
  const auto refs = refs_along_wall(0.0);
  const core::SafetyVerdict v =
      core::check_horizon(refs, ViewPose{Vector3d(0, -30, 0), 0}, wall().source(), SafetyParams{});
  EXPECT_EQ(v.reason, VetoReason::kStepTooLong);
  EXPECT_EQ(v.step, 0U);
}

TEST(Safety, GivenGeofence_WhenAReferenceLeavesPolygonOrBand_ThenGeofenceVeto) {
  SafetyParams s;
  s.geofence.vertices_map_m[0] = {-10, -10};
  s.geofence.vertices_map_m[1] = {10, -10};
  s.geofence.vertices_map_m[2] = {10, 12};
  s.geofence.vertices_map_m[3] = {-10, 12};
  s.geofence.vertex_count = 4;
  s.geofence.z_min_m = -5;
  s.geofence.z_max_m = 5;
  const auto refs = refs_along_wall(0.0);  // y = 15 is outside the polygon
  core::SafetyVerdict v = core::check_horizon(refs, ViewPose{}, wall().source(), s);
  EXPECT_EQ(v.reason, VetoReason::kOutsideGeofence);
  EXPECT_EQ(v.step, 2U);
  std::array<ViewPose, 1> high{ViewPose{Vector3d(0, 0, 6), 0}};
  v = core::check_horizon(high, ViewPose{}, wall().source(), s);
  EXPECT_EQ(v.reason, VetoReason::kOutsideGeofence);
  EXPECT_TRUE(s.geofence.contains(Vector3d(10, 0, 0)));  // on an edge counts as inside
  EXPECT_TRUE(s.geofence.contains(Vector3d(-10, -10, 0)));
  EXPECT_FALSE(s.geofence.contains(Vector3d(10.01, 0, 0)));
}

TEST(Safety, GivenConcaveGeofence_WhenTesting_ThenTheNotchIsOutside) {
  core::Geofence g;
  const std::array<Eigen::Vector2d, 6> u = {{{0, 0}, {30, 0}, {30, 30}, {20, 30}, {20, 10}, {0, 10}}};  // an L
  for (std::size_t i = 0; i < u.size(); ++i) {
    g.vertices_map_m[i] = u[i];
  }
  g.vertex_count = 6;
  EXPECT_TRUE(g.contains(Vector3d(5, 5, 0)));
  EXPECT_TRUE(g.contains(Vector3d(25, 25, 0)));
  EXPECT_FALSE(g.contains(Vector3d(5, 25, 0)));
}

TEST(Safety, GivenNonFiniteOrNoReference_WhenChecking_ThenRefused) {
  auto refs = refs_along_wall(0.0);
  refs[1].yaw_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(core::check_horizon(refs, ViewPose{}, wall().source(), SafetyParams{}).reason, VetoReason::kNonFinite);
  EXPECT_EQ(core::check_horizon({}, ViewPose{}, wall().source(), SafetyParams{}).reason, VetoReason::kEmptyHorizon);
}

TEST(Staleness, GivenEachSensorOlderThanItsLimit_WhenChecking_ThenThatSensorIsNamed) {
  const SafetyParams s;  // pose 0.1 s, lidar 0.5 s, imu 0.1 s
  const std::int64_t now = 10'000'000'000;
  EXPECT_EQ(core::check_staleness(now, {now, now, now}, s), core::StaleSensor::kNone);
  EXPECT_EQ(core::check_staleness(now, {now - 400'000'000, now, now}, s), core::StaleSensor::kNone);
  EXPECT_EQ(core::check_staleness(now, {now - 600'000'000, now, now}, s), core::StaleSensor::kLidar);
  EXPECT_EQ(core::check_staleness(now, {now, now - 200'000'000, now}, s), core::StaleSensor::kImu);
  EXPECT_EQ(core::check_staleness(now, {now, now, now - 200'000'000}, s), core::StaleSensor::kPose);
  EXPECT_EQ(core::check_staleness(now, {now + 5, now + 5, now + 5}, s), core::StaleSensor::kNone);
  const std::int64_t never = std::numeric_limits<std::int64_t>::min();
  EXPECT_EQ(core::check_staleness(now, {never, never, never}, s), core::StaleSensor::kPose);
  EXPECT_STREQ(core::to_string(core::StaleSensor::kLidar), "lidar");
}

// DESIGN 4.5: stale means *older than* the limit, so a sample exactly as old as the limit still
// counts and one nanosecond more does not - for each sensor, with its own limit.
TEST(Staleness, GivenAgeExactlyAtEachLimit_WhenChecking_ThenFreshAndOneNanosecondOlderIsStale) {
  SafetyParams s;
  s.pose_max_age_ns = 70'000'000;
  s.lidar_max_age_ns = 300'000'000;
  s.imu_max_age_ns = 20'000'000;
  const std::int64_t now = 10'000'000'000;
  EXPECT_EQ(core::check_staleness(now, {now - 300'000'000, now - 20'000'000, now - 70'000'000}, s),
            core::StaleSensor::kNone);
  EXPECT_EQ(core::check_staleness(now, {now - 300'000'001, now, now}, s), core::StaleSensor::kLidar);
  EXPECT_EQ(core::check_staleness(now, {now, now - 20'000'001, now}, s), core::StaleSensor::kImu);
  EXPECT_EQ(core::check_staleness(now, {now, now, now - 70'000'001}, s), core::StaleSensor::kPose);
}

}  // namespace
}  // namespace saflip
