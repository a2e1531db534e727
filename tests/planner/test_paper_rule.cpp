// planner.rule: paper (issue 14 section 4) runs the paper's step exactly: equations 1-5 with
// up x nu_x unnormalised, the landmark signs of DESIGN 4.4 as written, and none of saflip's
// refinements. Checked against the equations evaluated here, independently of core, on a face
// that leans back (where normalising nu_y, the face span, the climb measure and the distance at
// the reference would each change the answer).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "saflip/core/planner.hpp"
#include "saflip/core/view_step.hpp"
#include "scene.hpp"

namespace saflip {
namespace {

using core::SignRule;
using core::StepRule;
using core::ViewParams;
using core::ViewPose;
using Eigen::Vector3d;

constexpr double kDeg = std::numbers::pi / 180.0;

// A 70 degree face leaning back, x = 20 + z cot(70 deg), bumpy along y every 2 m so that the
// nearest point and a 14 m face span disagree. Grid 10 cm along y and up the slope.
test::Scene leaning_face() {
  test::Scene s;
  const double cot = 1.0 / std::tan(70.0 * kDeg);
  s.rings = 0;
  for (double y = -25.0; y <= 25.0 + 1e-9; y += 0.1) {
    std::uint32_t rings = 0;
    for (double z = -12.0; z <= 12.0 + 1e-9; z += 0.1) {
      const double bump = 0.3 * std::sin(y * std::numbers::pi / 2.0);
      s.points.emplace_back(static_cast<float>(20.0 + z * cot + bump), static_cast<float>(y), static_cast<float>(z));
      ++rings;
    }
    s.rings = rings;
    ++s.columns;
  }
  return s;
}

const test::IndexedScene& face() {
  static const test::IndexedScene s(leaning_face());
  return s;
}

struct Expected {
  Vector3d x_ref;
  double yaw;
};

// Equations 1-5 of the paper with the given signs, nearest points by brute force.
Expected paper_equations(const test::Scene& s, const Vector3d& x, int s_h, int s_v, const ViewParams& p) {
  const Vector3d p_nn = test::brute_nearest(s, x);
  const double d = (p_nn - x).norm();
  const Vector3d nu_x = (p_nn - x) / d;
  const Vector3d nu_y = Vector3d::UnitZ().cross(nu_x);  // not normalised
  const Vector3d nu_z = nu_x.cross(nu_y);
  const double d_hov = 2.0 * std::tan(p.hfov_rad / 2.0) * d * (1.0 - p.gamma_h);
  const double d_vov = 2.0 * std::tan(p.vfov_rad / 2.0) * d * (1.0 - p.gamma_v);
  const Vector3d x_ref = x + nu_x * (d - p.d_view_m) + s_h * nu_y * d_hov + s_v * nu_z * d_vov;
  const Vector3d nu_x_ref = test::brute_nearest(s, x_ref) - x_ref;
  return Expected{x_ref, std::atan2(nu_x_ref.y(), nu_x_ref.x()) - p.camera_yaw_rad};
}

ViewParams paper_params() {
  ViewParams p;
  p.rule = StepRule::kPaper;
  // Set, and ignored by the paper's rule.
  p.face_span_m = 14.0;
  p.distance_at_ref = true;
  return p;
}

void expect_matches(const core::ViewStep& step, const Expected& e) {
  ASSERT_EQ(step.status, core::StepStatus::kOk);
  EXPECT_NEAR(step.ref.p_map_m.x(), e.x_ref.x(), 1e-4);
  EXPECT_NEAR(step.ref.p_map_m.y(), e.x_ref.y(), 1e-4);
  EXPECT_NEAR(step.ref.p_map_m.z(), e.x_ref.z(), 1e-4);
  EXPECT_NEAR(step.ref.yaw_rad, e.yaw, 1e-5);
}

TEST(PaperRule, GivenFixedSigns_WhenStepping_ThenTheReferenceIsEquations1To5WithUpCrossNuXUnnormalised) {
  const ViewParams p = paper_params();
  const Vector3d x(1.0, 0.7, 3.0);
  for (const int s_h : {-1, 0, 1}) {
    for (const int s_v : {-1, 0, 1}) {
      const core::ViewStep step =
          core::view_step(face().source(), ViewPose{x, 0.0}, nullptr, SignRule::fixed_signs(s_h, s_v), p);
      expect_matches(step, paper_equations(face().scene(), x, s_h, s_v, p));
      // Unnormalised: |nu_y| = cos(elevation of nu_x) < 1 on a face leaning back.
      EXPECT_LT(step.frame.nu_y.norm(), 0.999);
    }
  }
  // saflip's default rule on the same step differs (normalised nu_y, face span, distance at ref).
  ViewParams saflip = p;
  saflip.rule = StepRule::kSaflip;
  const core::ViewStep ours =
      core::view_step(face().source(), ViewPose{x, 0.0}, nullptr, SignRule::fixed_signs(1, 1), saflip);
  const Expected paper = paper_equations(face().scene(), x, 1, 1, p);
  EXPECT_GT((ours.ref.p_map_m - paper.x_ref).norm(), 0.05);
}

TEST(PaperRule, GivenLandmarks_WhenDeciding_ThenTheSignsAreDesign44AsWrittenWithoutRefinements) {
  const ViewParams p = paper_params();
  const Vector3d x(1.0, 0.7, 3.0);
  const Vector3d p_nn = test::brute_nearest(face().scene(), x);
  const Vector3d nu_x = (p_nn - x).normalized();
  const Vector3d nu_y = Vector3d::UnitZ().cross(nu_x);
  const Vector3d nu_z = nu_x.cross(nu_y);
  const double d = (p_nn - x).norm();
  const double d_hov = 2.0 * std::tan(p.hfov_rad / 2.0) * d * (1.0 - p.gamma_h);
  const double d_vov = 2.0 * std::tan(p.vfov_rad / 2.0) * d * (1.0 - p.gamma_v);
  struct Case {
    Vector3d w;
    int s_h, s_v;
  };
  // Along the face; behind it and up (nu_z.(W - x) counts the depth: the paper's offset); within
  // half a step on both axes (reached); a landmark 30 m behind the face (saflip's corner rule would
  // carry on; the paper's rule takes its tangential offsets as they are).
  const Case cases[] = {{x + Vector3d(0, 20, 0), 1, 0},
                        {x + Vector3d(0, -20, 0), -1, 0},
                        {x + Vector3d(25, 0, 2.5), 0, 1},
                        {x + Vector3d(0, 0.2, 0.1), 0, 0},
                        {x + 50.0 * nu_x + Vector3d(0, 0.2, 0), 0, 0}};
  for (const Case& c : cases) {
    SignRule rule = SignRule::toward(c.w, 0.0);
    rule.paper = true;
    rule.max_landmark_depth_m = p.d_view_m;  // saflip's corner rule: ignored by the paper's
    rule.h_direction = -1;                   // and the crossing rule
    rule.vertical_phase = true;              // and the hysteresis
    const core::ViewStep step = core::view_step(face().source(), ViewPose{x, 0.0}, nullptr, rule, p);
    const double h = nu_y.dot(c.w - x);
    const double v = nu_z.dot(c.w - x);
    const int want_h = std::abs(h) > d_hov / 2.0 ? (h > 0 ? 1 : -1) : 0;
    const int want_v = want_h == 0 && std::abs(v) > d_vov / 2.0 ? (v > 0 ? 1 : -1) : 0;
    EXPECT_EQ(want_h, c.s_h) << c.w.transpose();  // the case table agrees with the equations
    EXPECT_EQ(want_v, c.s_v) << c.w.transpose();
    EXPECT_EQ(step.decision.signs.h, want_h) << c.w.transpose();
    EXPECT_EQ(step.decision.signs.v, want_v) << c.w.transpose();
    EXPECT_NEAR(step.decision.offset_h_m, h, 1e-6);
    EXPECT_NEAR(step.decision.offset_v_m, v, 1e-6);
    EXPECT_EQ(step.decision.reached, want_h == 0 && want_v == 0);
    expect_matches(step, paper_equations(face().scene(), x, want_h, want_v, p));
  }
}

TEST(PaperRule, GivenTwoRowsOnAPlaneWall_WhenFlownWithThePapersRule_ThenLandmarksInOrderAndDone) {
  const test::Scene wall = test::plane_x(20.0F, -30.0F, 60.0F, -22.0F, 12.0F, 0.5F);
  core::PlannerParams params;
  params.view.rule = StepRule::kPaper;
  core::MissionRoute r;
  for (const Vector3d& w : {Vector3d(20, 0, 0), Vector3d(20, 40, 0), Vector3d(20, 40, -10), Vector3d(20, 0, -10)}) {
    r.add(w);
  }
  auto planner = std::make_unique<core::Planner>();
  ASSERT_TRUE(planner->init(params, r, static_cast<std::uint32_t>(wall.points.size()), wall.rings));
  const test::Flight f = test::fly(*planner, wall, ViewPose{Vector3d(0, -20, 0), 0.0}, 200);
  ASSERT_EQ(f.final_state, core::MissionState::kDone);
  EXPECT_EQ(test::count_events(f, core::EventReason::kLandmarkReached), 3);
  for (const double dist : f.inspect_distance_m) {
    EXPECT_NEAR(dist, 20.0, 0.1);
  }
}

}  // namespace
}  // namespace saflip
