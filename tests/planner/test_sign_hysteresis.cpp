// The landmark sign rule's robustness guards (view_step.hpp SignRule): hysteresis - once the
// mission is in a vertical overlap switch, a horizontal offset between half and one step does not
// send it back to sweeping - and the depth guard for landmarks round a corner.
#include <gtest/gtest.h>

#include "saflip/core/view_step.hpp"

namespace {

using saflip::core::SignRule;
using saflip::core::SurfaceFrame;

// A wall ahead along +y: nu_y = -x (left of the view), nu_z = up.
SurfaceFrame wall_frame() {
  SurfaceFrame f;
  f.nu_x = Eigen::Vector3d::UnitY();
  f.nu_y = -Eigen::Vector3d::UnitX();
  f.nu_z = Eigen::Vector3d::UnitZ();
  f.d_m = 20.0;
  return f;
}

TEST(SignHysteresis, GivenOffsetBetweenHalfAndOneStep_WhenSweeping_ThenHorizontalStep) {
  SignRule rule = SignRule::toward({-4.0, 20.0, 8.0}, 0.0);  // 4 m along nu_y, 8 m up
  const auto d = saflip::core::decide_signs(rule, Eigen::Vector3d::Zero(), wall_frame(), 5.5, 3.3);
  EXPECT_EQ(d.signs.h, 1);
  EXPECT_EQ(d.signs.v, 0);
  EXPECT_FALSE(d.reached);
}

TEST(SignHysteresis, GivenSameOffset_WhenInVerticalPhase_ThenKeepsClimbing) {
  SignRule rule = SignRule::toward({-4.0, 20.0, 8.0}, 0.0);
  rule.vertical_phase = true;
  const auto d = saflip::core::decide_signs(rule, Eigen::Vector3d::Zero(), wall_frame(), 5.5, 3.3);
  EXPECT_EQ(d.signs.h, 0);
  EXPECT_EQ(d.signs.v, 1);
}

TEST(SignHysteresis, GivenOffsetBeyondOneStep_WhenInVerticalPhase_ThenSweepsAgain) {
  SignRule rule = SignRule::toward({-6.0, 20.0, 8.0}, 0.0);
  rule.vertical_phase = true;
  const auto d = saflip::core::decide_signs(rule, Eigen::Vector3d::Zero(), wall_frame(), 5.5, 3.3);
  EXPECT_EQ(d.signs.h, 1);
  EXPECT_EQ(d.signs.v, 0);
}

TEST(SignHysteresis, GivenVerticalDoneAndHorizontalWithinOneStep_WhenInVerticalPhase_ThenReached) {
  SignRule rule = SignRule::toward({-4.0, 20.0, 1.0}, 0.0);
  rule.vertical_phase = true;
  const auto d = saflip::core::decide_signs(rule, Eigen::Vector3d::Zero(), wall_frame(), 5.5, 3.3);
  EXPECT_EQ(d.signs.h, 0);
  EXPECT_EQ(d.signs.v, 0);
  EXPECT_TRUE(d.reached);
}

TEST(LandmarkDepth, GivenLandmarkFarBehindTheFaceInView_WhenTangentiallyAligned_ThenNotReachedAndSweepGoesOn) {
  // Round an external corner: W lies 30 m behind the surface seen, its tangential offset ~0.
  SignRule rule = SignRule::toward({-0.5, 50.0, 0.0}, 0.0);
  rule.max_landmark_depth_m = 20.0;
  const auto d = saflip::core::decide_signs(rule, Eigen::Vector3d::Zero(), wall_frame(), 5.5, 3.3);
  EXPECT_FALSE(d.reached);
  EXPECT_EQ(d.signs.h, 1);  // toward the side W lies on (+0.5 m along nu_y = -x)
  EXPECT_EQ(d.signs.v, 0);
}

TEST(LandmarkDepth, GivenLandmarkRoundTheCornerAtTheCornerLine_WhenDeciding_ThenTheSweepCarriesOnTheWayItCame) {
  // W lies 0.5 m to the -nu_y side (s_h = -1) of the corner line, but the sweep came with s_h = +1:
  // within half a step the side is noise (nu_x jitter), so the sweep goes on round the corner.
  SignRule rule = SignRule::toward({0.5, 50.0, 0.0}, 0.0);
  rule.max_landmark_depth_m = 20.0;
  const auto fresh = saflip::core::decide_signs(rule, Eigen::Vector3d::Zero(), wall_frame(), 5.5, 3.3);
  EXPECT_EQ(fresh.signs.h, -1);  // no sweep yet: the side the offset is on
  rule.sweep_h = 1;
  const auto d = saflip::core::decide_signs(rule, Eigen::Vector3d::Zero(), wall_frame(), 5.5, 3.3);
  EXPECT_EQ(d.signs.h, 1);
  EXPECT_FALSE(d.reached);
  rule.target_map_m = {4.0, 50.0, 0.0};  // beyond half a step: its side is clear, go there
  const auto far = saflip::core::decide_signs(rule, Eigen::Vector3d::Zero(), wall_frame(), 5.5, 3.3);
  EXPECT_EQ(far.signs.h, -1);
}

TEST(LandmarkDepth, GivenLandmarkOnARecededFace_WhenAligned_ThenReached) {
  // The face receded 8 m behind where W was drawn: W lies in front of the surface seen.
  SignRule rule = SignRule::toward({-0.5, 12.0, 0.0}, 0.0);
  rule.max_landmark_depth_m = 20.0;
  const auto d = saflip::core::decide_signs(rule, Eigen::Vector3d::Zero(), wall_frame(), 5.5, 3.3);
  EXPECT_TRUE(d.reached);
}

}  // namespace
