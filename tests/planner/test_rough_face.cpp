// What the landmark rule and the view step do on real rock rather than on a plane (view_step.hpp):
// offsets on a face that leans back, landmarks crossed within a step, the default locality per
// axis, the face span for yaw and offsets, and the view pose held at d_view from its own nearest
// point. Each guard is here because the simulated pit made the paper's rule misbehave without it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "saflip/core/view_step.hpp"
#include "scene.hpp"

namespace saflip {
namespace {

using core::SignRule;
using core::Signs;
using core::SurfaceFrame;
using core::ViewParams;
using core::ViewPose;
using core::ViewStep;
using Eigen::Vector3d;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kHov = 5.5;  // step lengths used by the pure sign-rule cases
constexpr double kVov = 3.3;

// A 70 deg bench face ahead along +y: the nearest point lies 20 deg below the horizon, so nu_z
// leans 20 deg into the rock.
SurfaceFrame leaning_face() {
  SurfaceFrame f;
  const double tilt = 20.0 * kDeg;
  f.nu_x = Vector3d(0.0, std::cos(tilt), -std::sin(tilt));
  f.nu_y = Vector3d(-1.0, 0.0, 0.0);
  f.nu_z = f.nu_x.cross(f.nu_y);
  f.d_m = 20.0;
  return f;
}

// A vertical wall ahead along +y.
SurfaceFrame wall() {
  SurfaceFrame f;
  f.nu_x = Vector3d::UnitY();
  f.nu_y = -Vector3d::UnitX();
  f.nu_z = Vector3d::UnitZ();
  f.d_m = 20.0;
  return f;
}

TEST(LeaningFace, GivenLandmarkAtTheVehiclesHeightDeepInFront_WhenDeciding_ThenNoVerticalOffset) {
  // 18 m along +y, same height: nu_z.(W - x) would read 18 sin 20 = 6.2 m "up" - the landmark's
  // depth (the recession) taken for height.
  const SurfaceFrame f = leaning_face();
  ASSERT_NEAR(f.nu_z.dot(Vector3d(0, 18, 0)), 6.16, 0.01);
  const auto d = core::decide_signs(SignRule::toward({0, 18, 0}, 0.0), Vector3d::Zero(), f, kHov, kVov);
  EXPECT_NEAR(d.offset_v_m, 0.0, 1e-12);
  EXPECT_EQ(d.signs.v, 0);
  EXPECT_TRUE(d.reached);
}

TEST(LeaningFace, GivenLandmarkAboveTheVehicle_WhenDeciding_ThenOffsetIsTheClimbAlongNuZ) {
  const SurfaceFrame f = leaning_face();
  const auto d = core::decide_signs(SignRule::toward({0, 30, 9.4}, 0.0), Vector3d::Zero(), f, kHov, kVov);
  EXPECT_NEAR(d.offset_v_m, 9.4 / std::cos(20.0 * kDeg), 1e-9);  // 10 m up the face
  EXPECT_EQ(d.signs.h, 0);
  EXPECT_EQ(d.signs.v, 1);
}

TEST(LeaningFace, GivenTheNearestPointSteeplyBelow_WhenDeciding_ThenTheTangentPlaneOffsetIsUsed) {
  // Looking 70 deg down at a floor: nu_z is nearly horizontal, the height no sweep direction.
  SurfaceFrame f;
  f.nu_x = Vector3d(0.0, std::cos(70.0 * kDeg), -std::sin(70.0 * kDeg));
  f.nu_y = Vector3d(-1.0, 0.0, 0.0);
  f.nu_z = f.nu_x.cross(f.nu_y);
  ASSERT_LT(f.nu_z.z(), 0.5);
  const Vector3d target(0, 10, 2);
  const auto d = core::decide_signs(SignRule::toward(target, 0.0), Vector3d::Zero(), f, kHov, kVov);
  EXPECT_NEAR(d.offset_v_m, f.nu_z.dot(target), 1e-12);
}

TEST(Crossing, GivenLandmarkJustPassedOnTheSweep_WhenDeciding_ThenNoStepBack) {
  // Sweeping with s_h = +1 (along nu_y = -x); W now lies 3 m behind: within one step, so passed.
  SignRule rule = SignRule::toward({3.0, 20.0, 0.0}, 0.0);
  const auto fresh = core::decide_signs(rule, Vector3d::Zero(), wall(), kHov, kVov);
  EXPECT_EQ(fresh.signs.h, -1);  // without the history it would step back
  rule.h_direction = 1;
  const auto d = core::decide_signs(rule, Vector3d::Zero(), wall(), kHov, kVov);
  EXPECT_EQ(d.signs.h, 0);
  EXPECT_EQ(d.signs.v, 0);
  EXPECT_TRUE(d.reached);
  EXPECT_DOUBLE_EQ(d.offset_h_m, -3.0);  // the offset itself is still reported
}

TEST(Crossing, GivenLandmarkMoreThanAStepBehind_WhenDeciding_ThenTheSweepTurnsBack) {
  SignRule rule = SignRule::toward({6.0, 20.0, 0.0}, 0.0);
  rule.h_direction = 1;
  const auto d = core::decide_signs(rule, Vector3d::Zero(), wall(), kHov, kVov);
  EXPECT_EQ(d.signs.h, -1);
  EXPECT_FALSE(d.reached);
}

TEST(Crossing, GivenRowHeightJustPassedInAVerticalSwitch_WhenDeciding_ThenTheSwitchEnds) {
  SignRule rule = SignRule::toward({0.0, 20.0, -2.0}, 0.0);  // 2 m below after climbing
  rule.vertical_phase = true;
  rule.v_direction = 1;
  const auto d = core::decide_signs(rule, Vector3d::Zero(), wall(), kHov, kVov);
  EXPECT_EQ(d.signs.v, 0);
  EXPECT_TRUE(d.reached);
  rule.v_direction = -1;  // descending toward it instead: not passed, carry on down
  const auto down = core::decide_signs(rule, Vector3d::Zero(), wall(), kHov, kVov);
  EXPECT_EQ(down.signs.v, -1);
  EXPECT_FALSE(down.reached);
}

TEST(Locality, GivenDefaultRadius_WhenTheRowIsMoreThanHalfAVerticalStepAway_ThenTheSwitchGoesOn) {
  // 2.2 m above: inside half a horizontal step (2.75), outside half a vertical one (1.65).
  const auto d = core::decide_signs(SignRule::toward({0.0, 20.0, 2.2}, 0.0), Vector3d::Zero(), wall(), kHov, kVov);
  EXPECT_EQ(d.signs.v, 1);
  EXPECT_FALSE(d.reached);
  const auto wide = core::decide_signs(SignRule::toward({0.0, 20.0, 2.2}, 2.5), Vector3d::Zero(), wall(), kHov, kVov);
  EXPECT_TRUE(wide.reached);  // an explicit radius applies to both axes
}

TEST(SignRuleAfter, GivenTheSignsOfAStep_WhenAdvancing_ThenDirectionsAndPhaseFollow) {
  const SignRule start = SignRule::toward({0, 0, 0}, 0.0);
  const SignRule h = start.after(Signs{-1, 0});
  EXPECT_EQ(h.h_direction, -1);
  EXPECT_EQ(h.v_direction, 0);
  EXPECT_FALSE(h.vertical_phase);
  const SignRule v = h.after(Signs{0, 1});
  EXPECT_EQ(v.h_direction, -1);  // kept: the horizontal history still applies
  EXPECT_EQ(v.v_direction, 1);
  EXPECT_TRUE(v.vertical_phase);
  EXPECT_EQ(h.sweep_h, -1);
  EXPECT_EQ(v.sweep_h, -1);  // a vertical step is not a sweep
  const SignRule still = v.after(Signs{0, 0});
  EXPECT_EQ(still.v_direction, 1);
  EXPECT_TRUE(still.vertical_phase);
}

// A wall y = 20 + a sin(2 pi x / wavelength): columns along x, rings along z.
test::Scene corrugated_wall(double amplitude_m, double wavelength_m) {
  test::Scene s;
  const float step = 0.05F;
  s.rings = 41;
  for (float x = -30.0F; x <= 30.0F; x += step) {
    const auto y = static_cast<float>(20.0 + amplitude_m * std::sin(2.0 * std::numbers::pi * x / wavelength_m));
    for (std::uint32_t r = 0; r < s.rings; ++r) {
      s.points.emplace_back(x, y, -10.0F + 0.5F * static_cast<float>(r));
    }
    ++s.columns;
  }
  return s;
}

TEST(FaceSpan, GivenAPlaneWall_WhenStepping_ThenTheSpanChangesNothing) {
  const test::IndexedScene plane(test::plane_y(20.0F, -30.0F, 30.0F, -10.0F, 10.0F, 0.05F));
  ViewParams p;
  const ViewPose start{Vector3d(0.3, 0.0, 0.0), 80.0 * kDeg};
  const ViewStep a = core::view_step(plane.source(), start, nullptr, SignRule::fixed_signs(1, 0), p);
  p.face_span_m = 14.0;
  const ViewStep b = core::view_step(plane.source(), start, nullptr, SignRule::fixed_signs(1, 0), p);
  EXPECT_NEAR(b.ref.yaw_rad, a.ref.yaw_rad, 1e-3);
  EXPECT_NEAR(b.ref.yaw_rad, 90.0 * kDeg, 1e-3);
  EXPECT_NEAR((b.ref.p_map_m - a.ref.p_map_m).norm(), 0.0, 1e-9);  // positions stay DESIGN 4.1's
}

TEST(FaceSpan, GivenACorrugatedWall_WhenStepping_ThenYawFollowsTheFaceNotTheBump) {
  // 0.3 m corrugation over 6 m: the local normal swings by up to atan(2 pi 0.3 / 6) = 17 deg, the
  // direction to the nearest point from 20 m by 7 deg.
  const test::IndexedScene rough(corrugated_wall(0.3, 6.0));
  ViewParams p;
  double worst_nearest = 0.0;
  double worst_span = 0.0;
  for (double x0 = -6.0; x0 <= 6.0; x0 += 0.25) {
    const ViewPose start{Vector3d(x0, 0.0, 0.0), 90.0 * kDeg};
    p.face_span_m = 0.0;
    const ViewStep a = core::view_step(rough.source(), start, nullptr, SignRule::fixed_signs(0, 0), p);
    p.face_span_m = 14.0;
    const ViewStep b = core::view_step(rough.source(), start, nullptr, SignRule::fixed_signs(0, 0), p);
    worst_nearest = std::max(worst_nearest, std::abs(a.ref.yaw_rad - 90.0 * kDeg));
    worst_span = std::max(worst_span, std::abs(b.ref.yaw_rad - 90.0 * kDeg));
  }
  EXPECT_GT(worst_nearest, 5.0 * kDeg);  // 7.4 deg
  EXPECT_LT(worst_span, 1.0 * kDeg);     // 0.1 deg
}

// An external corner at the origin, faces x = 0 (y >= 0) and y = 0 (x >= 0), whose points are as
// a LiDAR off the corner's diagonal sees them: range noise along its rays, +-0.1 m
// (deterministic), here along the diagonal itself.
test::Scene noisy_corner() {
  test::Scene s;
  s.rings = 21;
  std::uint32_t k = 0;
  const auto add = [&s, &k](float x, float y, float z) {
    const float n = 0.1F * static_cast<float>(std::sin(12.9898 * ++k)) * std::numbers::sqrt2_v<float> / 2.0F;
    s.points.emplace_back(x + n, y + n, z);
  };
  for (float t = 40.0F; t >= 0.0F; t -= 0.25F) {  // x = 0 face, from y = 40 to the edge
    for (std::uint32_t r = 0; r < s.rings; ++r) {
      add(0.0F, t, -10.0F + static_cast<float>(r));
    }
    ++s.columns;
  }
  for (float t = 0.25F; t <= 40.0F; t += 0.25F) {  // y = 0 face, from the edge to x = 40
    for (std::uint32_t r = 0; r < s.rings; ++r) {
      add(t, 0.0F, -10.0F + static_cast<float>(r));
    }
    ++s.columns;
  }
  return s;
}

TEST(FaceSpan, GivenAnExternalCorner_WhenSteppingRoundIt_ThenTheCameraFacesTheEdgeNotAChordOfItsNoise) {
  // Rounding the corner 20 m off its edge, the camera faces between the two faces' normals (0 and
  // 90 deg). Near the diagonal both span probes find the edge, and the chord between two edge
  // points centimetres apart points anywhere (in the simulated building corner it turned the
  // camera to 114 deg, toward the face behind the corner at 57 m, and the next step was vetoed
  // for its length): there the camera faces the nearest point itself.
  const test::IndexedScene corner(noisy_corner());
  ViewParams p;  // the default span, d_view
  for (double a = 185.0; a <= 265.0; a += 0.5) {
    const Vector3d x(20.0 * std::cos(a * kDeg), 20.0 * std::sin(a * kDeg), 0.3 * std::sin(7.0 * a));
    const ViewPose start{x, (a - 180.0) * kDeg};
    const ViewStep s = core::view_step(corner.source(), start, nullptr, SignRule::fixed_signs(0, 0), p);
    ASSERT_EQ(s.status, core::StepStatus::kOk) << a;
    EXPECT_GE(s.ref.yaw_rad, -5.0 * kDeg) << a;
    EXPECT_LE(s.ref.yaw_rad, 95.0 * kDeg) << a;
    if (a >= 215.0 && a <= 235.0) {
      const Vector3d to_edge = s.p_nn_ref_map_m - s.ref.p_map_m;
      EXPECT_NEAR(s.ref.yaw_rad, std::atan2(to_edge.y(), to_edge.x()), 1e-6) << a;
    }
  }
}

TEST(FaceSpan, GivenACorrugatedWall_WhenMeasuringTheLandmarkOffset_ThenTheBumpDoesNotMoveIt) {
  // W lies 18 m in front of the face, 10 m along it: the nearest point's tilt moves nu_y.(W - x)
  // by 18 sin(17 deg) = 5 m; the face over the span does not.
  const test::IndexedScene rough(corrugated_wall(0.3, 6.0));
  ViewParams p;
  p.face_span_m = 14.0;
  double worst = 0.0;
  for (double x0 = -3.0; x0 <= 3.0; x0 += 0.25) {
    const ViewPose start{Vector3d(x0, 0.0, 0.0), 90.0 * kDeg};
    const SignRule rule = SignRule::toward(Vector3d(x0 - 10.0, 18.0, 0.0), 0.0);
    const ViewStep s = core::view_step(rough.source(), start, nullptr, rule, p);
    worst = std::max(worst, std::abs(s.decision.offset_h_m - 10.0));
  }
  EXPECT_LT(worst, 1.0);
}

TEST(DistanceAtRef, GivenAFaceSetBackAboveALedge_WhenSwitchingUp_ThenTheViewPoseHoldsDView) {
  // A wall y = 20 up to z = -5, set back to y = 24 above it (a bench crest): climbing one vertical
  // step from z = 0, x_ref passes above the crest, which stays the nearest point but falls away.
  const test::IndexedScene ledge(test::join(test::plane_y(20.0F, -30.0F, 30.0F, -15.0F, -5.0F, 0.05F),
                                            test::plane_y(24.0F, -30.0F, 30.0F, -5.0F, 15.0F, 0.05F)));
  ViewParams p;
  p.distance_at_ref = false;
  const ViewPose start{Vector3d(0.0, 0.0, 0.0), 90.0 * kDeg};
  const ViewStep paper = core::view_step(ledge.source(), start, nullptr, SignRule::fixed_signs(0, 1), p);
  const Vector3d p_paper = test::brute_nearest(ledge.scene(), paper.ref.p_map_m);
  EXPECT_GT((p_paper - paper.ref.p_map_m).norm(), 20.25);  // 20.29
  EXPECT_NEAR(paper.d_ref_m, (p_paper - paper.ref.p_map_m).norm(), 1e-4);

  p.distance_at_ref = true;
  const ViewStep held = core::view_step(ledge.source(), start, nullptr, SignRule::fixed_signs(0, 1), p);
  const Vector3d p_held = test::brute_nearest(ledge.scene(), held.ref.p_map_m);
  EXPECT_NEAR((p_held - held.ref.p_map_m).norm(), p.d_view_m, 1e-3);
  EXPECT_NEAR(held.ref.yaw_rad, paper.ref.yaw_rad, 1e-9);  // moved along the line to p_nn
  EXPECT_GT(held.ref.p_map_m.y(), paper.ref.p_map_m.y());  // toward the ledge
}

}  // namespace
}  // namespace saflip
