// DESIGN 4.2: the horizon applies step 4.1 recursively against one scan.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "saflip/core/horizon.hpp"
#include "scene.hpp"

namespace saflip {
namespace {

using core::Horizon;
using core::SignRule;
using core::StepStatus;
using core::ViewParams;
using core::ViewPose;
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

// Counts the questions asked, to show the horizon asks two per step of one unchanged index.
class CountingSource final : public core::NearestSource {
 public:
  explicit CountingSource(const core::NearestSource& inner) : inner_(&inner) {}
  bool nearest(const Eigen::Vector3f& q, Eigen::Vector3f& p) const override {
    ++nearest_calls;
    return inner_->nearest(q, p);
  }
  [[nodiscard]] bool any_within(const Eigen::Vector3f& q, float r) const override { return inner_->any_within(q, r); }
  mutable int nearest_calls = 0;

 private:
  const core::NearestSource* inner_;
};

const test::IndexedScene& long_wall() {
  static const test::IndexedScene s(test::plane_x(20.0F, -50.0F, 400.0F, -2.0F, 2.0F, 0.25F));
  return s;
}

class HorizonLength : public ::testing::TestWithParam<std::uint32_t> {};

TEST_P(HorizonLength, GivenPlaneWall_WhenPlanningN_ThenNStepsEachFromThePreviousReferenceSatisfyingTheEquations) {
  ViewParams p = equations();
  p.horizon = GetParam();
  const ViewPose start{Vector3d(-5.0, 0.0, 0.0), 0.0};  // 25 m from the wall
  CountingSource counting(long_wall().source());
  Horizon h;
  ASSERT_EQ(core::plan_horizon(counting, start, SignRule::fixed_signs(1, 0), p, h), StepStatus::kOk);
  ASSERT_EQ(h.size, GetParam());
  EXPECT_EQ(counting.nearest_calls, static_cast<int>(2 * GetParam()));
  for (std::uint32_t k = 0; k < h.size; ++k) {
    const core::ViewStep& s = h.steps[k];
    const ViewPose& from = k == 0 ? start : h.steps[k - 1].ref;
    EXPECT_EQ(s.start.p_map_m, from.p_map_m) << "step " << k;
    // The equation, recomputed from an independent brute-force nearest point.
    const Vector3d p_nn = test::brute_nearest(long_wall().scene(), from.p_map_m);
    const double d = (p_nn - from.p_map_m).norm();
    const Vector3d nu_x = (p_nn - from.p_map_m) / d;
    const Vector3d nu_y = Vector3d::UnitZ().cross(nu_x).normalized();
    const double d_hov = 2.0 * std::tan(p.hfov_rad / 2.0) * d * (1.0 - p.gamma_h);
    const Vector3d x_ref = from.p_map_m + nu_x * (d - p.d_view_m) + nu_y * d_hov;
    EXPECT_LT((s.ref.p_map_m - x_ref).norm(), 1e-9) << "step " << k;
    // On a plane every reference sits at d_view, facing the wall, up to the 0.25 m grid's
    // quantisation of nu_x (<= 0.125 m laterally at 20 m tilts nu_x by 6 mrad: 3.5 cm over d_hov).
    EXPECT_NEAR(s.ref.p_map_m.x(), 0.0, 0.05) << "step " << k;
    EXPECT_NEAR(s.ref.yaw_rad, 0.0, 0.02) << "step " << k;
  }
  // Step 1 at d = 25, every later one at d = 20: the sweep advances by one d_hov per step.
  const double d_hov20 = 2.0 * std::tan(p.hfov_rad / 2.0) * 20.0 * 0.2;
  const double d_hov25 = 2.0 * std::tan(p.hfov_rad / 2.0) * 25.0 * 0.2;
  EXPECT_NEAR(h.steps[h.size - 1].ref.p_map_m.y(), d_hov25 + (h.size - 1) * d_hov20, 0.05 * h.size);
}

INSTANTIATE_TEST_SUITE_P(N, HorizonLength, ::testing::Values(1U, 5U, 50U));

TEST(Horizon, GivenExternalCorner_WhenSweepingPastIt_ThenTheHorizonTurnsTheCornerAndYawFollowsTheNewFace) {
  // Rock fills x >= 0, y >= 0. Face A: x = 0 (y >= 0), seen from -x. Face B: y = 0 (x >= 0),
  // seen from -y. The vehicle starts 20 m in front of face A and sweeps toward the corner.
  const test::IndexedScene corner(test::join(test::plane_x(0.0F, 0.0F, 80.0F, -10.0F, 10.0F, 0.25F),
                                             test::plane_y(0.0F, 0.0F, 320.0F, -10.0F, 10.0F, 0.25F)));
  ViewParams p = equations();
  p.horizon = 50;
  const ViewPose start{Vector3d(-20.0, 30.0, 0.0), 0.0};
  Horizon h;
  ASSERT_EQ(core::plan_horizon(corner.source(), start, SignRule::fixed_signs(-1, 0), p, h), StepStatus::kOk);
  ASSERT_EQ(h.size, 50U);
  // The first steps follow face A toward the corner, facing +x.
  EXPECT_NEAR(h.steps[0].ref.yaw_rad, 0.0, 0.02);
  EXPECT_NEAR(h.steps[0].ref.p_map_m.x(), -20.0, 1e-3);
  EXPECT_LT(h.steps[1].ref.p_map_m.y(), h.steps[0].ref.p_map_m.y());
  // The end of the horizon is on face B: 20 m in front of it, facing +y, moving along +x.
  const core::ViewStep& last = h.steps[h.size - 1];
  EXPECT_NEAR(last.ref.yaw_rad, 90.0 * kDeg, 1.0 * kDeg);
  EXPECT_NEAR(last.ref.p_map_m.y(), -20.0, 0.05);
  EXPECT_GT(last.ref.p_map_m.x(), 20.0);
  EXPECT_GT(last.ref.p_map_m.x(), h.steps[h.size - 2].ref.p_map_m.x());
  // Round the corner the stand-off is held within a step's worth of geometry: never closer than
  // d_view minus 0.5 m to the rock, never farther than d_view + d_hov.
  for (std::uint32_t k = 0; k < h.size; ++k) {
    EXPECT_GT(h.steps[k].frame.d_m, 19.5) << "step " << k;
    EXPECT_LT(h.steps[k].frame.d_m, 20.0 + 5.6) << "step " << k;
  }
  // Yaw turns monotonically from face A to face B (no flip-flop); the 0.25 m grid alone wobbles
  // it by a few tenths of a degree.
  for (std::uint32_t k = 1; k < h.size; ++k) {
    EXPECT_GE(h.steps[k].ref.yaw_rad, h.steps[k - 1].ref.yaw_rad - 0.8 * kDeg) << "step " << k;
  }
}

TEST(Horizon, GivenNoSurface_WhenPlanning_ThenEmptyHorizonSaysNoSurface) {
  const test::IndexedScene s(test::no_return());
  Horizon h;
  EXPECT_EQ(core::plan_horizon(s.source(), ViewPose{}, SignRule::fixed_signs(1, 0), equations(), h),
            StepStatus::kNoSurface);
  EXPECT_EQ(h.size, 0U);
}

TEST(Horizon, GivenLandmarkRule_WhenTheHorizonReachesTheLandmark_ThenLaterStepsHoldTangentially) {
  ViewParams p = equations();
  p.horizon = 10;
  const Vector3d landmark(20.0, 12.0, 0.0);
  Horizon h;
  ASSERT_EQ(
      core::plan_horizon(long_wall().source(), ViewPose{Vector3d::Zero(), 0.0}, SignRule::toward(landmark, 0.0), p, h),
      StepStatus::kOk);
  // d_hov = 5.54 m at 20 m: +5.54, +11.08, then within half a step -> signs 0 from then on.
  EXPECT_EQ(h.steps[0].decision.signs.h, 1);
  EXPECT_EQ(h.steps[1].decision.signs.h, 1);
  for (std::uint32_t k = 2; k < h.size; ++k) {
    EXPECT_EQ(h.steps[k].decision.signs.h, 0) << k;
    EXPECT_TRUE(h.steps[k].decision.reached) << k;
    // Held within the grid's quantisation of nu_x (0.25 m grid at 20 m).
    EXPECT_NEAR(h.steps[k].ref.p_map_m.y(), h.steps[1].ref.p_map_m.y(), 1e-3);
  }
}

}  // namespace
}  // namespace saflip

namespace saflip {
namespace {

TEST(Horizon, GivenAPlannedFirstStep_WhenExtending_ThenTheSameHorizonAsPlanningAllAtOnce) {
  core::ViewParams p = equations();
  p.horizon = 7;
  const core::ViewPose start{Eigen::Vector3d(-5.0, 0.0, 0.0), 0.0};
  const auto rule = core::SignRule::fixed_signs(1, 1);
  core::Horizon whole;
  ASSERT_EQ(core::plan_horizon(long_wall().source(), start, rule, p, whole), core::StepStatus::kOk);
  core::Horizon pieces;
  pieces.steps[0] = core::view_step(long_wall().source(), start, nullptr, rule, p);
  pieces.size = 1;
  pieces.status = core::StepStatus::kOk;
  ASSERT_EQ(core::extend_horizon(long_wall().source(), rule, p, pieces), core::StepStatus::kOk);
  ASSERT_EQ(pieces.size, whole.size);
  for (std::uint32_t k = 0; k < whole.size; ++k) {
    EXPECT_EQ(pieces.steps[k].ref.p_map_m, whole.steps[k].ref.p_map_m) << k;
    EXPECT_EQ(pieces.steps[k].ref.yaw_rad, whole.steps[k].ref.yaw_rad) << k;
  }
  core::Horizon empty;
  empty.size = 0;
  empty.status = core::StepStatus::kNoSurface;
  EXPECT_EQ(core::extend_horizon(long_wall().source(), rule, p, empty), core::StepStatus::kNoSurface);
  EXPECT_EQ(empty.size, 0U);
}

}  // namespace
}  // namespace saflip
