// DESIGN 4.1 pinned term by term on hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "saflip/core/frames.hpp"
#include "saflip/core/view_step.hpp"
#include "scene.hpp"

namespace saflip {
namespace {

using core::SignRule;
using core::StepStatus;
using core::ViewParams;
using core::ViewPose;
using core::ViewStep;
using Eigen::Vector3d;

constexpr double kDeg = std::numbers::pi / 180.0;

// DESIGN 4.1 as written: saflip's refinements (face span, distance at the reference) off.
core::ViewParams equations() {
  core::ViewParams p{};
  p.face_span_m = 0.0;
  p.distance_at_ref = false;
  p.hov_at_level_distance = false;
  p.limit_image_shift = false;
  return p;
}

double expected_d_hov(double d) {
  return 2.0 * std::tan(69.4 * kDeg / 2.0) * d * (1.0 - 0.8);
}
double expected_d_vov(double d) {
  return 2.0 * std::tan(45.0 * kDeg / 2.0) * d * (1.0 - 0.8);
}

void expect_near(const Vector3d& a, const Vector3d& b, double tol) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(a.z(), b.z(), tol);
}

// A wall x = 25 m, dense enough (5 cm) that the nearest grid point lies within 2.5 cm of the foot.
const test::IndexedScene& wall_25m() {
  static const test::IndexedScene s(test::plane_x(25.0F, -20.0F, 20.0F, -10.0F, 10.0F, 0.05F));
  return s;
}

TEST(ViewStep, GivenPlaneWall25mAhead_WhenStepping_ThenEveryTermMatchesTheHandComputation) {
  const ViewParams p = equations();  // paper defaults: d_view 20, alpha 69.4, beta 45, gamma 0.8
  const ViewPose start{Vector3d::Zero(), 0.0};
  const ViewStep s = core::view_step(wall_25m().source(), start, nullptr, SignRule::fixed_signs(1, 0), p);

  ASSERT_EQ(s.status, StepStatus::kOk);
  expect_near(s.frame.p_nn_map_m, Vector3d(25, 0, 0), 1e-6);
  EXPECT_NEAR(s.frame.d_m, 25.0, 1e-6);
  expect_near(s.frame.nu_x, Vector3d::UnitX(), 1e-9);
  expect_near(s.frame.nu_y, Vector3d::UnitY(), 1e-9);  // up x nu_x: left of the view direction
  expect_near(s.frame.nu_z, Vector3d::UnitZ(), 1e-9);
  EXPECT_FALSE(s.frame.nu_y_kept);
  EXPECT_NEAR(s.d_insp_m, 5.0, 1e-6);  // toward the wall
  EXPECT_NEAR(s.d_hov_m, expected_d_hov(25.0), 1e-6);
  EXPECT_NEAR(s.d_hov_m, 6.9243, 1e-4);  // 2 tan(34.7 deg) 25 (1 - 0.8) = 10 tan(34.7 deg)
  EXPECT_NEAR(s.d_vov_m, expected_d_vov(25.0), 1e-6);
  expect_near(s.ref.p_map_m, Vector3d(5.0, expected_d_hov(25.0), 0.0), 1e-6);
  // Yaw at x_ref: the nearest point to x_ref is straight ahead on the wall, so yaw ~ 0.
  EXPECT_NEAR(s.ref.yaw_rad, 0.0, 2e-3);
  EXPECT_FALSE(s.yaw_kept);
}

TEST(ViewStep, GivenAFaceLeaningBack60Deg_WhenStepping_ThenTheHorizontalStepIsTakenAtTheLevelDistance) {
  // x = 20 + z cot(60 deg): from the origin the nearest point lies d = 20 sin(60 deg) = 17.3 m away
  // along nu_x = (sin 60, 0, -cos 60), and the level camera meets the face at x = 20: its image
  // is as wide as at 20 m, so d_hov is taken there.
  const test::IndexedScene leaning(test::leaning_x(20.0, 60.0, -20.0, 20.0, -15.0, 15.0, 0.25));
  ViewParams p = equations();
  p.hov_at_level_distance = true;
  const ViewPose start{Vector3d::Zero(), 0.0};
  const ViewStep s = core::view_step(leaning.source(), start, nullptr, SignRule::fixed_signs(1, 0), p);
  ASSERT_EQ(s.status, StepStatus::kOk);
  EXPECT_NEAR(s.frame.d_m, 20.0 * std::sin(60.0 * kDeg), 0.01);
  EXPECT_NEAR(s.d_hov_m, expected_d_hov(20.0), 0.05);  // 0.75 m more than at d
  p.hov_at_level_distance = false;                     // DESIGN 4.1 as written: at d
  const ViewStep at_d = core::view_step(leaning.source(), start, nullptr, SignRule::fixed_signs(1, 0), p);
  EXPECT_NEAR(at_d.d_hov_m, expected_d_hov(at_d.frame.d_m), 1e-9);
}

TEST(ViewStep, GivenEverySignPair_WhenStepping_ThenReferenceIsTheDesignSum) {
  const ViewParams p = equations();
  const ViewPose start{Vector3d::Zero(), 0.0};
  for (int s_h = -1; s_h <= 1; ++s_h) {
    for (int s_v = -1; s_v <= 1; ++s_v) {
      const ViewStep s = core::view_step(wall_25m().source(), start, nullptr, SignRule::fixed_signs(s_h, s_v), p);
      ASSERT_EQ(s.status, StepStatus::kOk);
      EXPECT_EQ(s.decision.signs.h, s_h);
      EXPECT_EQ(s.decision.signs.v, s_v);
      const Vector3d expected(5.0, s_h * expected_d_hov(25.0), s_v * expected_d_vov(25.0));
      expect_near(s.ref.p_map_m, expected, 1e-6);
    }
  }
}

TEST(ViewStep, GivenSignsOutsideTheSet_WhenStepping_ThenTheyAreClampedToUnitSigns) {
  const ViewParams p = equations();
  const ViewStep s = core::view_step(wall_25m().source(), ViewPose{}, nullptr, SignRule::fixed_signs(7, -3), p);
  EXPECT_EQ(s.decision.signs.h, 1);
  EXPECT_EQ(s.decision.signs.v, -1);
}

TEST(ViewStep, GivenCameraYawedLeft_WhenStepping_ThenReferenceYawSubtractsCameraYaw) {
  ViewParams p = equations();
  p.camera_yaw_rad = 90.0 * kDeg;  // camera looks out of the left side
  const ViewStep s = core::view_step(wall_25m().source(), ViewPose{Vector3d::Zero(), -90.0 * kDeg}, nullptr,
                                     SignRule::fixed_signs(0, 0), p);
  ASSERT_EQ(s.status, StepStatus::kOk);
  expect_near(s.ref.p_map_m, Vector3d(5, 0, 0), 1e-6);
  // The surface is along +x (yaw 0) so the body must yaw to 0 - 90 deg for the camera to face it.
  EXPECT_NEAR(s.ref.yaw_rad, -90.0 * kDeg, 1e-9);
}

TEST(ViewStep, GivenWallAboveVehicle_WhenStepping_ThenNuYFallsBackToHeadingLeftAndTheVehicleStillMoves) {
  // A ceiling at z = 10 m: the nearest point is straight up, up x nu_x = 0. The paper's
  // unnormalised nu_y would be zero here and the lateral step would vanish (the original stall).
  ViewParams p = equations();
  p.d_view_m = 6.0;
  const double yaw = 0.3;
  const Vector3d left(-std::sin(yaw), std::cos(yaw), 0.0);
  // A grid point exactly above x_ref too, so that nu'_x is vertical there as well.
  const Vector3d above_ref = Vector3d(0, 0, 10.0) + left * expected_d_hov(10.0);
  const test::IndexedScene ceiling(test::join(test::plane_z(10.0F, -30.0F, 30.0F, -30.0F, 30.0F, 0.25F),
                                              test::single_point(above_ref.cast<float>())));
  const ViewPose start{Vector3d::Zero(), yaw};
  const ViewStep s = core::view_step(ceiling.source(), start, nullptr, SignRule::fixed_signs(1, 0), p);
  ASSERT_EQ(s.status, StepStatus::kOk);
  expect_near(s.frame.nu_x, Vector3d::UnitZ(), 1e-9);
  EXPECT_TRUE(s.frame.nu_y_kept);
  expect_near(s.frame.nu_y, left, 1e-9);
  expect_near(s.frame.nu_z, Vector3d::UnitZ().cross(left), 1e-9);
  EXPECT_NEAR(s.frame.nu_y.norm(), 1.0, 1e-12);
  const Vector3d expected = Vector3d(0, 0, 4.0) + left * expected_d_hov(10.0);
  expect_near(s.ref.p_map_m, expected, 1e-6);
  // nu'_x at x_ref is vertical too: its heading is undefined, the yaw is kept.
  EXPECT_TRUE(s.yaw_kept);
  EXPECT_DOUBLE_EQ(s.ref.yaw_rad, yaw);

  // Second step: the previous nu_y (not the heading) is kept.
  const Vector3d prev(0.6, 0.8, 0.0);
  const ViewStep s2 = core::view_step(ceiling.source(), s.ref, &prev, SignRule::fixed_signs(1, 0), p);
  ASSERT_EQ(s2.status, StepStatus::kOk);
  EXPECT_TRUE(s2.frame.nu_y_kept);
  expect_near(s2.frame.nu_y, prev, 1e-6);  // the point above x_ref is float-rounded
  EXPECT_GT((s2.ref.p_map_m - s.ref.p_map_m).norm(), 0.9 * expected_d_hov(6.0));
}

TEST(ViewStep, GivenSteepButNotDegenerateNearestPoint_WhenStepping_ThenNuYIsNormalised) {
  // Nearest point 80 deg above: |up x nu_x| = cos(80 deg) = 0.17, above the 1e-3 threshold.
  const Vector3d p_nn(std::cos(80 * kDeg) * 12.0, 0.0, std::sin(80 * kDeg) * 12.0);
  const test::IndexedScene s1(test::single_point(p_nn.cast<float>()));
  const ViewStep s = core::view_step(s1.source(), ViewPose{}, nullptr, SignRule::fixed_signs(1, 0), equations());
  ASSERT_EQ(s.status, StepStatus::kOk);
  EXPECT_FALSE(s.frame.nu_y_kept);
  EXPECT_NEAR(s.frame.nu_y.norm(), 1.0, 1e-6);
  expect_near(s.frame.nu_y, Vector3d::UnitY(), 1e-6);
  EXPECT_NEAR(s.frame.nu_x.dot(s.frame.nu_z), 0.0, 1e-6);
}

TEST(ViewStep, GivenEmptySurface_WhenStepping_ThenStatusIsNoSurfaceAndReferenceIsTheStart) {
  const test::IndexedScene s(test::no_return());
  const ViewPose start{Vector3d(1, 2, 3), 0.5};
  const ViewStep step = core::view_step(s.source(), start, nullptr, SignRule::fixed_signs(1, 0), equations());
  EXPECT_EQ(step.status, StepStatus::kNoSurface);
  expect_near(step.ref.p_map_m, start.p_map_m, 0.0);
}

// An internal corner: face A y = 0 (x 0..80), face B x = 0 (y 0..80), the rock at x <= 0, y <= 0.
const test::IndexedScene& internal_corner() {
  static const test::IndexedScene s(test::join(test::plane_y(0.0F, 0.0F, 80.0F, -10.0F, 10.0F, 0.25F),
                                               test::plane_x(0.0F, 0.0F, 80.0F, -10.0F, 10.0F, 0.25F)));
  return s;
}

TEST(ViewStep, GivenAFaceAheadAcrossAnInternalCorner_WhenStepping_ThenTheSpanIgnoresItAndTheYawStaysSquare) {
  // From (32, 20) facing A, the step toward the corner ends at (26.5, 20): its face-span probe
  // 10 m on finds face B 16.5 m off, square to A. The chord to it turned the camera toward the
  // corner a span before the corner.
  const ViewParams p;
  const ViewStep s = core::view_step(internal_corner().source(), ViewPose{Vector3d(32, 20, 0), -90.0 * kDeg}, nullptr,
                                     SignRule::toward(Vector3d(0, 0, 0), 0.0), p);
  ASSERT_EQ(s.status, StepStatus::kOk);
  EXPECT_NEAR(s.ref.p_map_m.x(), 32.0 - expected_d_hov(20.0), 0.05);
  EXPECT_NEAR(s.ref.p_map_m.y(), 20.0, 0.05);
  EXPECT_NEAR(s.ref.yaw_rad, -90.0 * kDeg, 0.5 * kDeg);
  EXPECT_FALSE(s.turned_in_place);
}

TEST(ViewStep, GivenTheVehicleDViewFromBothFacesOfAnInternalCorner_WhenStepping_ThenItTurnsInPlaceByAtMostAStep) {
  const ViewParams p;
  const double limit_rad = std::asin(0.75 * expected_d_hov(20.0) / 20.0);
  // Facing A from (20.3, 20), 20 m from A: the step toward the corner along A ends 20 m from B,
  // back here, facing B.
  const Vector3d x(20.3, 20, 0);
  const ViewStep s = core::view_step(internal_corner().source(), ViewPose{x, -90.0 * kDeg}, nullptr,
                                     SignRule::toward(Vector3d(0, 0, 0), 0.0), p);
  ASSERT_EQ(s.status, StepStatus::kOk);
  EXPECT_TRUE(s.turned_in_place);
  EXPECT_EQ(s.turn_sign, -1);  // toward B, on the right
  EXPECT_NEAR((s.ref.p_map_m - x).norm(), 0.0, 0.05);
  EXPECT_NEAR(core::wrap_pi(s.ref.yaw_rad + 90.0 * kDeg), -limit_rad, 0.5 * kDeg);
  EXPECT_FALSE(s.decision.reached);  // the corner is 45 deg off the camera's heading
  // Turning on, the way it began; the corner lies 2.6 deg off the heading it turns to: reached.
  SignRule rule = SignRule::toward(Vector3d(0, 0, 0), 0.0);
  rule.turn_direction = -1;
  const ViewStep on = core::view_step(internal_corner().source(), ViewPose{x, -126.0 * kDeg}, nullptr, rule, p);
  ASSERT_EQ(on.status, StepStatus::kOk);
  EXPECT_TRUE(on.turned_in_place);
  EXPECT_NEAR(core::wrap_pi(on.ref.yaw_rad + 126.0 * kDeg), -limit_rad, 0.5 * kDeg);
  EXPECT_TRUE(on.decision.reached);
  // The same turn begun the other way carries on that way.
  rule.turn_direction = 1;
  const ViewStep back = core::view_step(internal_corner().source(), ViewPose{x, -126.0 * kDeg}, nullptr, rule, p);
  EXPECT_EQ(back.turn_sign, 1);
}

TEST(ViewStep, GivenVehicleOnASurfacePoint_WhenStepping_ThenStatusIsOnSurface) {
  const ViewPose start{Vector3d(25, 0, 0), 0.0};
  const ViewStep step = core::view_step(wall_25m().source(), start, nullptr, SignRule::fixed_signs(1, 0), equations());
  EXPECT_EQ(step.status, StepStatus::kOnSurface);
}

TEST(SignRule, GivenLandmarkFarAlongTheFace_WhenDeciding_ThenHorizontalSweepTowardIt) {
  core::SurfaceFrame f;  // nu = x, y, z
  const double d_hov = 5.0;
  const double d_vov = 3.0;
  const auto rule = SignRule::toward(Vector3d(20, -30, 8), 0.0);
  const auto d = core::decide_signs(rule, Vector3d::Zero(), f, d_hov, d_vov);
  EXPECT_EQ(d.signs.h, -1);
  EXPECT_EQ(d.signs.v, 0);
  EXPECT_FALSE(d.reached);
  EXPECT_DOUBLE_EQ(d.offset_h_m, -30.0);
  EXPECT_DOUBLE_EQ(d.offset_v_m, 8.0);  // the depth (x = 20) plays no part
}

TEST(SignRule, GivenHorizontalOffsetWithinHalfAStep_WhenDeciding_ThenVerticalOverlapSwitch) {
  core::SurfaceFrame f;
  const auto d = core::decide_signs(SignRule::toward(Vector3d(50, 2.4, -8), 0.0), Vector3d::Zero(), f, 5.0, 3.0);
  EXPECT_EQ(d.signs.h, 0);
  EXPECT_EQ(d.signs.v, -1);
  EXPECT_FALSE(d.reached);
}

TEST(SignRule, GivenBothOffsetsInsideLocality_WhenDeciding_ThenReachedAndNoLateralMotion) {
  core::SurfaceFrame f;
  const auto d = core::decide_signs(SignRule::toward(Vector3d(-40, 2.4, 1.0), 0.0), Vector3d::Zero(), f, 5.0, 3.0);
  EXPECT_EQ(d.signs.h, 0);
  EXPECT_EQ(d.signs.v, 0);
  EXPECT_TRUE(d.reached);
}

TEST(SignRule, GivenLocalityRadiusSmallerThanHalfAStep_WhenNoWholeStepHelps_ThenStillReached) {
  core::SurfaceFrame f;
  const auto d = core::decide_signs(SignRule::toward(Vector3d(0, 1.0, 1.0), 0.1), Vector3d::Zero(), f, 5.0, 3.0);
  EXPECT_TRUE(d.reached);
  const auto far = core::decide_signs(SignRule::toward(Vector3d(0, 1.0, 1.6), 2.0), Vector3d::Zero(), f, 5.0, 3.0);
  EXPECT_TRUE(far.reached);  // within the 2 m radius although a vertical step would apply
  EXPECT_EQ(far.signs.v, 1);
}

}  // namespace
}  // namespace saflip
