// DESIGN 11, issue 14 section 4: a non-finite value - in the pose estimate, in a scan point that
// survives the filter, or in a parameter - never becomes a reference. Each path is refused at the
// boundary, counted, and the mission holds at a finite pose (or sends nothing).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "saflip/core/planner.hpp"
#include "scene.hpp"

namespace saflip {
namespace {

using core::EventReason;
using core::MissionState;
using core::Planner;
using core::PlannerParams;
using core::ViewPose;
using Eigen::Vector3d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

const test::Scene& wall() {
  static const test::Scene s = test::plane_x(20.0F, -30.0F, 60.0F, -22.0F, 12.0F, 0.5F);
  return s;
}

core::MissionRoute two_landmarks() {
  core::MissionRoute r;
  r.add(Vector3d(20, 0, 0));
  r.add(Vector3d(20, 40, 0));
  return r;
}

core::MissionInput input(std::int64_t t_ns, const ViewPose& pose) {
  return core::MissionInput{t_ns, pose, core::SensorTimes{t_ns, t_ns, t_ns}};
}

core::ScanView scan_of(const test::Scene& s, const core::Transform& T = core::Transform::Identity()) {
  return core::ScanView{s.points, s.rings, s.columns, T};
}

bool finite(const core::MissionOutput& out) {
  if (!out.reference.p_map_m.allFinite() || !std::isfinite(out.reference.yaw_rad)) {
    return false;
  }
  for (const ViewPose& p : out.accepted()) {
    if (!p.p_map_m.allFinite() || !std::isfinite(p.yaw_rad)) {
      return false;
    }
  }
  return true;
}

// Flies a few cycles on the wall and returns the last pose estimate the planner was given.
ViewPose fly_a_little(Planner& planner, int cycles) {
  ViewPose vehicle{Vector3d(0, -20, 0), 0.0};
  ViewPose given = vehicle;
  EXPECT_TRUE(planner.mission().start(0, vehicle));
  for (int k = 1; k <= cycles; ++k) {
    given = vehicle;
    const core::MissionOutput& out = planner.cycle(scan_of(wall()), input(k * test::kCycle_ns, given));
    EXPECT_TRUE(out.has_reference);
    vehicle = out.reference;
  }
  return given;
}

TEST(NonFinite, GivenNaNPoseInFlight_WhenCycling_ThenHoldAtTheLastFinitePoseCountedAndResumesWhenFinite) {
  for (const ViewPose& bad :
       {ViewPose{Vector3d(kNaN, 0, 0), 0.0}, ViewPose{Vector3d(0, 0, kInf), 0.0}, ViewPose{Vector3d(1, 2, 3), kNaN}}) {
    auto planner = std::make_unique<Planner>();
    ASSERT_TRUE(planner->init(PlannerParams{}, two_landmarks(), static_cast<std::uint32_t>(wall().points.size()),
                              wall().rings));
    const ViewPose last = fly_a_little(*planner, 5);
    planner->mission().events().clear();

    const core::MissionOutput& held = planner->cycle(scan_of(wall()), input(6 * test::kCycle_ns, bad));
    EXPECT_EQ(held.state, MissionState::kHold);
    ASSERT_TRUE(held.has_reference);
    EXPECT_TRUE(finite(held));
    EXPECT_EQ(held.reference.p_map_m, last.p_map_m);  // the last finite pose, not the refused one
    EXPECT_EQ(held.reference.yaw_rad, last.yaw_rad);
    EXPECT_EQ(planner->mission().non_finite_poses(), 1U);
    ASSERT_EQ(planner->mission().events().size(), 1U);
    EXPECT_EQ(planner->mission().events().events()[0].reason, EventReason::kNonFiniteInput);

    // Still non-finite, even past the hold timeout: keeps holding there, plans nothing from it.
    const std::int64_t late = 6 * test::kCycle_ns + PlannerParams{}.safety.hold_timeout_ns + 1;
    const core::MissionOutput& still = planner->cycle(scan_of(wall()), input(late, bad));
    EXPECT_EQ(still.state, MissionState::kHold);
    EXPECT_TRUE(finite(still));
    EXPECT_EQ(still.reference.p_map_m, last.p_map_m);
    EXPECT_EQ(planner->mission().non_finite_poses(), 2U);

    // A finite pose again: the mission flies on (here the timeout has passed: RETURN).
    const core::MissionOutput& after = planner->cycle(scan_of(wall()), input(late + 1, last));
    EXPECT_NE(after.state, MissionState::kHold);
    EXPECT_TRUE(after.has_reference);
    EXPECT_TRUE(finite(after));
    EXPECT_EQ(planner->mission().non_finite_references(), 0U);
  }
}

TEST(NonFinite, GivenNaNPoseBeforeAnyFinitePose_WhenStarting_ThenRefusedAndNothingIsSent) {
  auto planner = std::make_unique<Planner>();
  ASSERT_TRUE(
      planner->init(PlannerParams{}, two_landmarks(), static_cast<std::uint32_t>(wall().points.size()), wall().rings));
  EXPECT_FALSE(planner->mission().start(0, ViewPose{Vector3d(kNaN, 0, 0), 0.0}));
  EXPECT_EQ(planner->mission().state(), MissionState::kIdle);
  const core::MissionOutput& out = planner->cycle(scan_of(wall()), input(1, ViewPose{Vector3d(kNaN, 0, 0), 0.0}));
  EXPECT_EQ(out.state, MissionState::kIdle);
  EXPECT_FALSE(out.has_reference);
  EXPECT_EQ(planner->mission().non_finite_poses(), 1U);
}

TEST(NonFinite, GivenNaNYawOnTheFirstCycle_WhenCycling_ThenHoldAtTheStartPose) {
  auto planner = std::make_unique<Planner>();
  ASSERT_TRUE(
      planner->init(PlannerParams{}, two_landmarks(), static_cast<std::uint32_t>(wall().points.size()), wall().rings));
  const ViewPose start{Vector3d(0, -20, 0), 0.3};
  ASSERT_TRUE(planner->mission().start(0, start));
  const core::MissionOutput& out = planner->cycle(scan_of(wall()), input(1, ViewPose{start.p_map_m, kNaN}));
  EXPECT_EQ(out.state, MissionState::kHold);
  ASSERT_TRUE(out.has_reference);
  EXPECT_EQ(out.reference.p_map_m, start.p_map_m);
  EXPECT_EQ(out.reference.yaw_rad, start.yaw_rad);
}

TEST(NonFinite, GivenNonFiniteSensorTransform_WhenCycling_ThenScanRefusedCountedAndTheMissionHoldsFinite) {
  auto planner = std::make_unique<Planner>();
  ASSERT_TRUE(
      planner->init(PlannerParams{}, two_landmarks(), static_cast<std::uint32_t>(wall().points.size()), wall().rings));
  const ViewPose last = fly_a_little(*planner, 3);
  core::Transform T = core::Transform::Identity();
  T.translation() = Vector3d(0, kNaN, 0);
  const core::MissionOutput& out = planner->cycle(scan_of(wall(), T), input(4 * test::kCycle_ns, last));
  EXPECT_EQ(planner->scan().refused_scans(), 1U);
  EXPECT_EQ(planner->refused_scans(), 1U);
  EXPECT_EQ(out.state, MissionState::kHold);  // no surface
  EXPECT_EQ(out.surface, core::StepStatus::kNoSurface);
  ASSERT_TRUE(out.has_reference);
  EXPECT_TRUE(finite(out));
  EXPECT_EQ(out.reference.p_map_m, last.p_map_m);
}

TEST(NonFinite, GivenAFinitePointThatOverflowsInMap_WhenTheFilterKeepsIt_ThenItIsDroppedAndCounted) {
  // The filter off (the paper's raw mode) keeps every finite sensor point; one corrupt return at
  // 3e38 m overflows to infinity once moved into map. It must not reach the surface set.
  test::Scene s = wall();
  s.points[7] = Eigen::Vector3f(3.0e38F, 0.0F, 0.0F);
  PlannerParams params;
  params.filter.mode = core::FilterMode::kNone;
  auto planner = std::make_unique<Planner>();
  ASSERT_TRUE(planner->init(params, two_landmarks(), static_cast<std::uint32_t>(s.points.size()), s.rings));
  const ViewPose start{Vector3d(0, -20, 0), 0.0};
  ASSERT_TRUE(planner->mission().start(0, start));
  core::Transform T = core::Transform::Identity();
  T.translation() = Vector3d(1.0e38, 0, 0);  // map origin far from the sensor's, as a bad fix could make it
  const core::ScanView scan = scan_of(s, T);
  const ViewPose vehicle{Vector3d(1.0e38, -20, 0), 0.0};  // the same far place, finite
  const core::MissionOutput& out = planner->cycle(scan, input(1, vehicle));
  EXPECT_EQ(planner->scan().non_finite_points(), 1U);
  EXPECT_EQ(planner->scan().kept_points(), planner->scan().finite_points() - 1U);
  for (const Eigen::Vector3f& p : planner->scan().surface_map()) {
    EXPECT_FALSE(p.array().isInf().any());
  }
  EXPECT_TRUE(!out.has_reference || finite(out));
}

TEST(NonFinite, GivenAnyParameterNaN_WhenInitialising_ThenTheCheckRefusesAndThePlannerDoesNotStart) {
  using Field = double*;
  PlannerParams p;
  // Every floating-point parameter; geofence z bounds must be finite too (a band, not a wish).
  const auto fields = [](PlannerParams& q) {
    return std::vector<Field>{&q.view.d_view_m,
                              &q.view.hfov_rad,
                              &q.view.vfov_rad,
                              &q.view.gamma_h,
                              &q.view.gamma_v,
                              &q.view.camera_yaw_rad,
                              &q.view.face_span_m,
                              &q.filter.margin_rad,
                              &q.filter.range_min_m,
                              &q.filter.range_max_m,
                              &q.filter.ground_band_m,
                              &q.mission.locality_radius_m,
                              &q.mission.return_tolerance_m,
                              &q.safety.clearance_min_m,
                              &q.safety.step_max_m,
                              &q.safety.geofence.z_min_m,
                              &q.safety.geofence.z_max_m};
  };
  const std::size_t n = fields(p).size();
  for (std::size_t i = 0; i < n; ++i) {
    for (const double bad : {kNaN, kInf, -kInf}) {
      PlannerParams q;
      *fields(q)[i] = bad;
      EXPECT_NE(core::check(q), core::ParamsCheck::kOk) << "field " << i << " = " << bad;
      auto planner = std::make_unique<Planner>();
      EXPECT_FALSE(planner->init(q, two_landmarks(), 16, 4)) << "field " << i << " = " << bad;
    }
  }
  // A geofence vertex.
  PlannerParams q;
  q.safety.geofence.vertex_count = 3;
  q.safety.geofence.vertices_map_m[0] = Eigen::Vector2d(0, 0);
  q.safety.geofence.vertices_map_m[1] = Eigen::Vector2d(100, 0);
  q.safety.geofence.vertices_map_m[2] = Eigen::Vector2d(kNaN, 100);
  EXPECT_EQ(core::check(q), core::ParamsCheck::kBadSafety);
  // A landmark.
  core::MissionRoute r = two_landmarks();
  r.add(Vector3d(20, kNaN, 0));
  auto planner = std::make_unique<Planner>();
  EXPECT_FALSE(planner->init(PlannerParams{}, r, 16, 4));
}

}  // namespace
}  // namespace saflip
