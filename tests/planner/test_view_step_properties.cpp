// DESIGN 4.1-4.2 as properties: over random valid parameters (d_view, both FOVs, both overlaps, N,
// camera yaw, each drawn on its own so no two coincide) and random poses in front of generated
// faces (a leaning rough plane, a concave curved wall, a corner), every step and every horizon is
// checked against a reference written here in double precision with a brute-force nearest point,
// and against the invariants: the components of x_ref - x along nu_x, nu_y, nu_z are d_insp,
// s_h d_hov and s_v d_vov; the yaw faces the nearest point from x_ref, less psi_cam; the horizon
// holds N steps, each starting at the reference before it.
//
// The hand-computed tests (test_view_step.cpp) all run the paper's parameters, where gamma_h =
// gamma_v and the FOVs are in one ratio: a term taking the other axis's value passes them. Here it
// cannot. Every case prints its seed; SAFLIP_PROPERTY_SEED=<n> replays a run from base seed n.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "saflip/core/frames.hpp"
#include "saflip/core/horizon.hpp"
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

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

std::uint32_t base_seed() {
  const char* env = std::getenv("SAFLIP_PROPERTY_SEED");
  return env != nullptr ? static_cast<std::uint32_t>(std::strtoul(env, nullptr, 10)) : 20'260'617U;
}

double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// Two draws from one range, at least `gap` apart, so a term that takes the other's value shows.
void distinct_pair(std::mt19937& rng, double lo, double hi, double gap, double& a, double& b) {
  a = uniform(rng, lo, hi);
  do {
    b = uniform(rng, lo, hi);
  } while (std::abs(a - b) < gap);
}

ViewParams random_params(std::mt19937& rng) {
  ViewParams p;
  p.d_view_m = uniform(rng, 8.0, 30.0);
  distinct_pair(rng, 30.0 * kDeg, 100.0 * kDeg, 10.0 * kDeg, p.hfov_rad, p.vfov_rad);
  distinct_pair(rng, 0.55, 0.95, 0.08, p.gamma_h, p.gamma_v);
  p.horizon = std::uniform_int_distribution<std::uint32_t>(1, 8)(rng);
  p.camera_yaw_rad = uniform(rng, -kPi, kPi);
  // DESIGN 4.1's step without saflip's refinements (no face span, no distance at the reference,
  // d_hov at d itself, no limit on the image's shift), which reference_step() below restates term
  // by term.
  p.face_span_m = 0.0;
  p.distance_at_ref = false;
  p.hov_at_level_distance = false;
  p.limit_image_shift = false;
  return p;
}

// A face in front of the origin, facing it, organised like a scan (columns along the face, rings
// up it): the kind is picked by the seed. Rough by a few centimetres, so no two points tie.
test::Scene random_face(std::mt19937& rng, int kind) {
  const double azimuth = uniform(rng, -kPi, kPi);  // direction from the origin to the face
  const double dist = uniform(rng, 15.0, 40.0);
  const double lean = uniform(rng, 0.0, 25.0 * kDeg);  // the face leans back by this from vertical
  const Vector3d n(std::cos(azimuth), std::sin(azimuth), 0.0);
  const Vector3d along(-n.y(), n.x(), 0.0);
  std::normal_distribution<double> rough(0.0, 0.05);
  test::Scene s;
  s.columns = 72;
  s.rings = 36;
  const double spacing = 2.5;
  for (std::uint32_t c = 0; c < s.columns; ++c) {
    const double u = (static_cast<double>(c) - s.columns / 2.0) * spacing;
    for (std::uint32_t r = 0; r < s.rings; ++r) {
      const double h = (static_cast<double>(r) - s.rings / 2.0) * spacing;
      Vector3d p;
      if (kind == 0) {  // leaning plane
        p = n * (dist + h * std::tan(lean)) + along * u + Vector3d::UnitZ() * h;
      } else if (kind == 1) {  // concave wall: an arc of radius R around the origin
        const double radius = dist * 1.5;
        const double a = u / radius;
        p = (n * std::cos(a) + along * std::sin(a)) * (radius + h * std::tan(lean)) + Vector3d::UnitZ() * h;
        p -= n * (radius - dist);
      } else {  // external corner: two planes meeting at u = 0, the second turned by 60 deg
        const Vector3d turned = std::cos(60.0 * kDeg) * along - std::sin(60.0 * kDeg) * n;
        p = n * (dist + h * std::tan(lean)) + (u < 0.0 ? along * u : turned * u) + Vector3d::UnitZ() * h;
      }
      p += Vector3d(rough(rng), rough(rng), rough(rng));
      s.points.push_back(p.cast<float>());
    }
  }
  return s;
}

// The reference: brute-force nearest point in double; `tied` when the runner-up is too close for
// a float query to be sure of the same winner.
struct Nearest {
  Vector3d p = Vector3d::Zero();
  bool tied = false;
};
Nearest reference_nearest(const test::Scene& s, const Vector3d& q) {
  double best = std::numeric_limits<double>::infinity();
  double second = best;
  Nearest out;
  for (const Eigen::Vector3f& pf : s.points) {
    const Vector3d p = pf.cast<double>();
    const double d = (p - q).norm();
    if (d < best) {
      second = best;
      best = d;
      out.p = p;
    } else if (d < second) {
      second = d;
    }
  }
  out.tied = second - best < 1e-3;
  return out;
}

// DESIGN 4.1 written out again, term by term, for one start pose and fixed signs.
struct Expected {
  bool usable = false;  // false: a near tie or a degenerate frame; the case proves nothing
  Vector3d nu_x, nu_y, nu_z;
  double d = 0.0, d_hov = 0.0, d_vov = 0.0, d_insp = 0.0;
  Vector3d x_ref;
  Vector3d p_nn_ref;
  bool yaw_defined = false;
  double yaw = 0.0;
};
Expected reference_step(const test::Scene& s, const Vector3d& x, const ViewParams& p, int s_h, int s_v) {
  Expected e;
  const Nearest nn = reference_nearest(s, x);
  const Vector3d delta = nn.p - x;
  e.d = delta.norm();
  e.nu_x = delta / e.d;
  const Vector3d cross = Vector3d::UnitZ().cross(e.nu_x);
  if (nn.tied || cross.norm() < 0.05) {
    return e;
  }
  e.nu_y = cross.normalized();
  e.nu_z = e.nu_x.cross(e.nu_y);
  e.d_hov = 2.0 * std::tan(p.hfov_rad / 2.0) * e.d * (1.0 - p.gamma_h);
  e.d_vov = 2.0 * std::tan(p.vfov_rad / 2.0) * e.d * (1.0 - p.gamma_v);
  e.d_insp = e.d - p.d_view_m;
  e.x_ref = x + e.nu_x * e.d_insp + s_h * e.nu_y * e.d_hov + s_v * e.nu_z * e.d_vov;
  const Nearest at_ref = reference_nearest(s, e.x_ref);
  if (at_ref.tied) {
    return e;
  }
  e.p_nn_ref = at_ref.p;
  const Vector3d v = at_ref.p - e.x_ref;
  e.yaw_defined = std::hypot(v.x(), v.y()) > 0.05 * v.norm();
  e.yaw = std::atan2(v.y(), v.x()) - p.camera_yaw_rad;
  e.usable = true;
  return e;
}

double angle_between(double a, double b) {
  return std::abs(std::remainder(a - b, 2.0 * kPi));
}

std::string describe(std::uint32_t seed, const ViewParams& p, int s_h, int s_v) {
  return "seed " + std::to_string(seed) + ": d_view " + std::to_string(p.d_view_m) + " hfov " +
         std::to_string(p.hfov_rad / kDeg) + " vfov " + std::to_string(p.vfov_rad / kDeg) + " gamma_h " +
         std::to_string(p.gamma_h) + " gamma_v " + std::to_string(p.gamma_v) + " N " + std::to_string(p.horizon) +
         " psi_cam " + std::to_string(p.camera_yaw_rad / kDeg) + " s_h " + std::to_string(s_h) + " s_v " +
         std::to_string(s_v);
}

// Checks one planned step against the reference and the invariants. Returns whether it was usable.
bool check_step(const test::Scene& scene, const ViewStep& step, const ViewParams& p, int s_h, int s_v) {
  const Expected e = reference_step(scene, step.start.p_map_m, p, s_h, s_v);
  if (!e.usable) {
    return false;
  }
  constexpr double kTol = 1e-6;
  EXPECT_EQ(step.status, StepStatus::kOk);
  EXPECT_LT((step.frame.p_nn_map_m - (e.nu_x * e.d + step.start.p_map_m)).norm(), kTol);
  EXPECT_NEAR(step.frame.d_m, e.d, kTol);
  EXPECT_LT((step.frame.nu_x - e.nu_x).norm(), kTol);
  EXPECT_LT((step.frame.nu_y - e.nu_y).norm(), kTol);
  EXPECT_LT((step.frame.nu_z - e.nu_z).norm(), kTol);
  EXPECT_NEAR(step.d_hov_m, e.d_hov, kTol);
  EXPECT_NEAR(step.d_vov_m, e.d_vov, kTol);
  EXPECT_NEAR(step.d_insp_m, e.d_insp, kTol);
  EXPECT_EQ(step.decision.signs.h, s_h);
  EXPECT_EQ(step.decision.signs.v, s_v);
  EXPECT_LT((step.ref.p_map_m - e.x_ref).norm(), 1e-5);
  // The invariants, in the frame the reference computed: the step is exactly the three terms.
  const Vector3d moved = step.ref.p_map_m - step.start.p_map_m;
  EXPECT_NEAR(moved.dot(e.nu_x), e.d_insp, 1e-5);
  EXPECT_NEAR(moved.dot(e.nu_y), s_h * e.d_hov, 1e-5);
  EXPECT_NEAR(moved.dot(e.nu_z), s_v * e.d_vov, 1e-5);
  EXPECT_LT((step.p_nn_ref_map_m - e.p_nn_ref).norm(), kTol);
  if (e.yaw_defined) {
    EXPECT_FALSE(step.yaw_kept);
    EXPECT_LT(angle_between(step.ref.yaw_rad, e.yaw), 1e-6);
    // psi_ref + psi_cam is the direction from x_ref to its nearest point.
    const Vector3d to_face = e.p_nn_ref - step.ref.p_map_m;
    const double heading = step.ref.yaw_rad + p.camera_yaw_rad;
    EXPECT_NEAR(std::cos(heading) * to_face.y() - std::sin(heading) * to_face.x(), 0.0, 1e-5 * to_face.norm());
    EXPECT_GT(std::cos(heading) * to_face.x() + std::sin(heading) * to_face.y(), 0.0);
  }
  return true;
}

constexpr int kCases = 240;

// Stand-off poses in front of the face: between 0.6 and 1.6 d_view from the origin side, at
// random heights and yaws.
ViewPose random_start(std::mt19937& rng, const test::Scene& scene) {
  const Vector3d centre = scene.points[scene.points.size() / 2].cast<double>();
  const Vector3d toward(centre.x(), centre.y(), 0.0);
  const double back = uniform(rng, 0.0, 0.6);
  const Vector3d side = Vector3d(-toward.y(), toward.x(), 0.0).normalized();
  ViewPose start;
  start.p_map_m = toward * back + side * uniform(rng, -20.0, 20.0) + Vector3d::UnitZ() * uniform(rng, -15.0, 15.0);
  start.yaw_rad = uniform(rng, -kPi, kPi);
  return start;
}

TEST(ViewStepProperties, GivenRandomParametersFacesAndPoses_WhenStepping_ThenEveryTermMatchesTheReference) {
  const std::uint32_t seed0 = base_seed();
  int usable = 0;
  for (int i = 0; i < kCases; ++i) {
    const std::uint32_t seed = seed0 + static_cast<std::uint32_t>(i);
    std::mt19937 rng(seed);
    const ViewParams p = random_params(rng);
    const int s_h = std::uniform_int_distribution<int>(-1, 1)(rng);
    const int s_v = std::uniform_int_distribution<int>(-1, 1)(rng);
    const test::IndexedScene scene(random_face(rng, i % 3));
    const ViewPose start = random_start(rng, scene.scene());
    SCOPED_TRACE(describe(seed, p, s_h, s_v));
    const ViewStep step = core::view_step(scene.source(), start, nullptr, SignRule::fixed_signs(s_h, s_v), p);
    usable += check_step(scene.scene(), step, p, s_h, s_v) ? 1 : 0;
    if (HasFailure()) {
      return;  // one seed's report is enough to replay it
    }
  }
  EXPECT_GT(usable, kCases * 9 / 10);  // the property ran, not skipped
}

TEST(HorizonProperties, GivenRandomParametersFacesAndPoses_WhenPlanning_ThenNStepsEachFromThePreviousReference) {
  const std::uint32_t seed0 = base_seed() + 100'000U;
  int usable = 0;
  int steps = 0;
  for (int i = 0; i < kCases / 2; ++i) {
    const std::uint32_t seed = seed0 + static_cast<std::uint32_t>(i);
    std::mt19937 rng(seed);
    const ViewParams p = random_params(rng);
    const int s_h = std::uniform_int_distribution<int>(-1, 1)(rng);
    const int s_v = std::uniform_int_distribution<int>(-1, 1)(rng);
    const test::IndexedScene scene(random_face(rng, i % 3));
    const ViewPose start = random_start(rng, scene.scene());
    SCOPED_TRACE(describe(seed, p, s_h, s_v));
    core::Horizon h;
    const StepStatus status = core::plan_horizon(scene.source(), start, SignRule::fixed_signs(s_h, s_v), p, h);
    ASSERT_EQ(status, StepStatus::kOk);
    ASSERT_EQ(h.size, p.horizon);
    for (std::uint32_t k = 0; k < h.size; ++k) {
      const ViewStep& step = h.steps[k];
      const ViewPose& from = k == 0 ? start : h.steps[k - 1].ref;
      EXPECT_EQ(step.start.p_map_m, from.p_map_m) << "step " << k;
      EXPECT_EQ(step.start.yaw_rad, from.yaw_rad) << "step " << k;
      EXPECT_EQ(&h.reference(k), &step.ref);
      ++steps;
      usable += check_step(scene.scene(), step, p, s_h, s_v) ? 1 : 0;
    }
    if (HasFailure()) {
      return;
    }
  }
  EXPECT_GT(usable, steps * 8 / 10);
}

// The step lengths alone, over the whole valid range (0 < FOV < pi, 0 < gamma < 1): each axis
// uses its own FOV and its own overlap, and scales with d.
TEST(ViewStepProperties, GivenRandomValidParameters_WhenStepLengthsComputed_ThenEachAxisUsesItsOwnFovAndOverlap) {
  const std::uint32_t seed0 = base_seed() + 200'000U;
  for (int i = 0; i < 500; ++i) {
    const std::uint32_t seed = seed0 + static_cast<std::uint32_t>(i);
    std::mt19937 rng(seed);
    ViewParams p;
    distinct_pair(rng, 1.0 * kDeg, 170.0 * kDeg, 1.0 * kDeg, p.hfov_rad, p.vfov_rad);
    distinct_pair(rng, 0.01, 0.99, 0.01, p.gamma_h, p.gamma_v);
    const double d = uniform(rng, 0.5, 150.0);
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_NEAR(core::horizontal_step_m(p, d), 2.0 * std::tan(p.hfov_rad / 2.0) * d * (1.0 - p.gamma_h), 1e-9 * d);
    EXPECT_NEAR(core::vertical_step_m(p, d), 2.0 * std::tan(p.vfov_rad / 2.0) * d * (1.0 - p.gamma_v), 1e-9 * d);
  }
}

}  // namespace
}  // namespace saflip
