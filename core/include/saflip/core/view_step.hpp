#pragma once
// One view-pose step of the planner (DESIGN 4.1), exactly as the design writes it:
//
//   p_nn  = nearest surface point to x;  d = |p_nn - x|
//   nu_x  = (p_nn - x) / d
//   nu_y  = normalize(up x nu_x)   -- kept from the previous step (or the camera heading's left
//           vector on the first step) when |up x nu_x| < 1e-3: the nearest point is straight above
//           or below and up x nu_x has no direction. The paper and the original code leave it
//           unnormalised, which stalls the vehicle on steep faces.
//   nu_z  = nu_x x nu_y
//   d_hov = 2 tan(alpha/2) d (1 - gamma_H),  d_vov = 2 tan(beta/2) d (1 - gamma_V),  d_insp = d - d_view
//   x_ref = x + nu_x d_insp + s_h nu_y d_hov + s_v nu_z d_vov
//   psi_ref = atan2(nu'_x.y, nu'_x.x) - psi_cam, nu'_x re-evaluated at x_ref (nearest point to
//           x_ref); when nu'_x is (nearly) vertical its heading is undefined and the start yaw is kept.
//
// saflip's rule takes d_hov at the level distance d / max(|nu_x,xy|, sin 50 deg) instead of d
// (ViewParams::hov_at_level_distance): the camera looks level, so on a face leaning back its
// footprint is that much wider (the paper's rule keeps d).
//
// Where the face turns under the camera faster than a step can follow (an internal corner: the
// face ahead, seen in the filter's cone widened ahead, becomes the nearest), saflip's rule does not
// translate and turn at once: a horizontal step whose image would move more than 1.5 horizontal
// steps across (the point d_view ahead of the camera, square to the start's heading) goes only as
// far as fits (bisection, at least a quarter step), or else turns in place toward the heading the
// whole step would take by at most 0.75 of a step, and on the way it began (SignRule::
// turn_direction). Turning in place, a landmark the camera looks straight at (within half a step
// across) is reached: one drawn in the corner is d_view or more along both faces from every pose
// d_view from both, so its tangential offsets never fall within a step.
//
// The signs s_h, s_v come from a SignRule: fixed (the paper: s_h = s_v = +1; tests), or steering
// toward a landmark in the face's tangent plane (DESIGN 4.4).
//
// All functions: no allocation, O(two nearest queries), pure, any thread.

#include <Eigen/Core>
#include <cstdint>
#include <limits>

#include "saflip/core/nearest_source.hpp"
#include "saflip/core/planner_params.hpp"
#include "saflip/core/pose.hpp"

namespace saflip::core {

/// Below this |up x nu_x| the horizontal direction of nu_x is undefined (DESIGN 4.1).
inline constexpr double kDegenerateCross = 1e-3;
/// Closer than this to the nearest point, nu_x has no direction: the step refuses.
inline constexpr double kMinSurfaceDistance_m = 1e-6;

/// Signs of the horizontal and vertical terms, each in {-1, 0, +1}.
struct Signs {
  int h = 1;
  int v = 0;
};

enum class StepStatus : std::uint8_t {
  kOk,
  kNoSurface,  // the surface of interest is empty
  kOnSurface,  // x lies on a surface point: nu_x is undefined
};
[[nodiscard]] const char* to_string(StepStatus s);

/// The frame the surface defines at a point (steps 1 and 2).
struct SurfaceFrame {
  Eigen::Vector3d p_nn_map_m = Eigen::Vector3d::Zero();
  double d_m = 0.0;
  Eigen::Vector3d nu_x = Eigen::Vector3d::UnitX();
  Eigen::Vector3d nu_y = Eigen::Vector3d::UnitY();
  Eigen::Vector3d nu_z = Eigen::Vector3d::UnitZ();
  bool nu_y_kept = false;  // degenerate up x nu_x: nu_y is the fallback
  // With a face span (ViewParams::face_span_m): the horizontal direction of the face over that
  // span, left of the view, which the landmark offsets then use instead of nu_y.
  bool has_face_left = false;
  Eigen::Vector3d face_left = Eigen::Vector3d::UnitY();
};

/// Steps 1-2 at x. `fallback_nu_y` is used when up x nu_x is degenerate (it is projected to be
/// orthogonal to nu_x and normalised; if that too is degenerate, any horizontal unit vector is used).
StepStatus surface_frame(const NearestSource& surface, const Eigen::Vector3d& x_map_m,
                         const Eigen::Vector3d& fallback_nu_y, SurfaceFrame& out);
/// The paper's steps 1-2: nu_y = up x nu_x unnormalised (|nu_y| = cos(elevation of nu_x)), nu_z =
/// nu_x x nu_y; the fallback only where up x nu_x vanishes below 1e-3 (DESIGN 4.1).
StepStatus surface_frame_paper(const NearestSource& surface, const Eigen::Vector3d& x_map_m,
                               const Eigen::Vector3d& fallback_nu_y, SurfaceFrame& out);

/// How the mission chooses the signs (DESIGN 4.4).
struct SignRule {
  enum class Kind : std::uint8_t { kFixed, kTowardTarget };
  Kind kind = Kind::kFixed;
  Signs fixed{};
  Eigen::Vector3d target_map_m = Eigen::Vector3d::Zero();  // landmark W_j (kTowardTarget)
  double locality_radius_m = 0.0;                          // 0 = half a step on each axis
  // In a vertical overlap switch the horizontal sweep resumes only beyond a whole horizontal step,
  // not half: on a rough face the nearest point (and so nu_y) jitters, and a landmark lying metres
  // off the face swings across the half-step gate, which flipped the mission between sweeping and
  // switching for minutes in the simulated pit (hysteresis).
  bool vertical_phase = false;
  // A landmark lying this far behind the surface in view (along nu_x, beyond d) is not on the face
  // being inspected - typically it is round an external corner, where its tangential offsets
  // vanish at the corner line - so it is never "reached" there and the sweep carries on toward
  // it (and round the corner). 0 = off. Recession stays far below it: the mission uses d_view.
  double max_landmark_depth_m = 0.0;
  // The signs of the last horizontal and vertical steps taken toward this target (0 = none yet).
  // An offset that has changed sign against them, by no more than one step, was crossed: that
  // axis is done. Without it a landmark near the middle of a step (or one the face's jitter moves
  // across a gate) has the vehicle step back and forth over it - the simulated pit did so for a
  // minute and a half at the end of a row, on the curved face and at the bench crests.
  int h_direction = 0;
  int v_direction = 0;
  // The sign of the last horizontal step of the mission, toward any target (0 = none yet). A
  // landmark round a corner lies within half a step of the corner line tangentially, where the
  // side its offset is on flips with every jitter of nu_x: there the sweep carries on the way it
  // came (the simulated building corner stepped back and forth twice before turning without it).
  int sweep_h = 0;
  // The way the last step turned in place (+1 left, -1 right; 0 = the last step was not a turn in
  // place). In an internal corner the nearest point flips between the two faces, and in the frame
  // of each the corner's landmark lies toward the other: turning toward each step's own heading
  // swung the camera back and forth until the horizon ran into the face ahead. A turn in place
  // carries on the way it began until a whole step fits again.
  int turn_direction = 0;
  // The paper's rule (StepRule::kPaper): offsets nu_y.(W - x) and nu_z.(W - x), half-step gates,
  // none of the refinements above (vertical_phase, the depth and the directions are ignored).
  bool paper = false;
  // No reference lower than this (map z; -inf = none). The LiDAR does not see the ground under
  // the vehicle (a VLP-16 tilted 10 deg forward sees it no nearer than 2.1 x the height), so the
  // clearance check cannot refuse a reference sinking toward it: the mission gives the lowest
  // height the operator put in the route, which the view steps (a vertical switch overshooting
  // by up to half a step, d_insp along a nu_x that points down at a toe) never go below. Ignored
  // by the paper's rule.
  double min_z_m = -std::numeric_limits<double>::infinity();

  static SignRule fixed_signs(int s_h, int s_v) {
    return SignRule{Kind::kFixed,
                    Signs{s_h, s_v},
                    {},
                    0.0,
                    false,
                    0.0,
                    0,
                    0,
                    0,
                    0,
                    false,
                    -std::numeric_limits<double>::infinity()};
  }
  static SignRule toward(const Eigen::Vector3d& target_map_m, double locality_radius_m) {
    return SignRule{Kind::kTowardTarget,
                    Signs{0, 0},
                    target_map_m,
                    locality_radius_m,
                    false,
                    0.0,
                    0,
                    0,
                    0,
                    0,
                    false,
                    -std::numeric_limits<double>::infinity()};
  }
  /// This rule after a step with signs `taken`: the directions and the phase it leaves behind.
  [[nodiscard]] SignRule after(const Signs& taken) const {
    SignRule next = *this;
    if (taken.h != 0) {
      next.h_direction = taken.h;
      next.sweep_h = taken.h;
      next.vertical_phase = false;
    } else if (taken.v != 0) {
      next.v_direction = taken.v;
      next.vertical_phase = true;
    }
    return next;
  }
};

/// The landmark rule of DESIGN 4.4, from x with the frame (nu_y, nu_z) and step sizes:
/// offsets h = nu_y.(W - x) (face_left.(W - x) when the frame has one) and v = the distance along nu_z that brings x to
/// W's height, (W - x).z / nu_z.z - on a vertical face exactly nu_z.(W - x); on a face leaning back it keeps the
/// landmark's depth out, which nu_z.(W - x) would not (nu_z leans into the rock). Facing a floor or ceiling (nu_z.z <
/// 0.5) v = nu_z.(W - x). The depth along nu_x is ignored: the landmark came from an old model;
///   |h| > d_hov/2            -> s_h = sign(h), s_v = 0   (horizontal sweep)
///   else |v| > d_vov/2       -> s_h = 0, s_v = sign(v)   (vertical overlap switch)
///   else                     -> s_h = s_v = 0
/// where an offset counts as 0 once crossed: its sign is against the rule's direction for that axis
/// and it is within one step (d_hov, d_vov) - the vehicle has passed the landmark on that axis.
/// `reached` when |h| and |v| are both within the locality radius (default d_hov/2, d_vov/2), or when no whole step can
/// bring the vehicle closer (both signs zero) - otherwise a locality radius below half a step would hold the vehicle in
/// front of its landmark for ever.
struct SignDecision {
  Signs signs{};
  bool reached = false;
  double offset_h_m = 0.0;
  double offset_v_m = 0.0;
};
SignDecision decide_signs(const SignRule& rule, const Eigen::Vector3d& x_map_m, const SurfaceFrame& frame,
                          double d_hov_m, double d_vov_m);

/// Everything one step computed: the tests pin each term.
struct ViewStep {
  StepStatus status = StepStatus::kNoSurface;
  ViewPose start{};
  SurfaceFrame frame{};
  double d_hov_m = 0.0;
  double d_vov_m = 0.0;
  double d_insp_m = 0.0;
  SignDecision decision{};
  ViewPose ref{};
  Eigen::Vector3d p_nn_ref_map_m = Eigen::Vector3d::Zero();  // nearest point to x_ref (yaw)
  double d_ref_m = 0.0;   // |p_nn_ref - x_ref| before ViewParams::distance_at_ref moved x_ref
  bool yaw_kept = false;  // nu'_x was vertical: ref yaw = start yaw
  // The face turned under the camera faster than the horizontal step could follow, and no
  // shortened step fitted: it turned in place (turn_sign: +1 left, -1 right; 0 when it did not).
  bool turned_in_place = false;
  int turn_sign = 0;
};

/// Step overlap lengths at distance d (step 3).
[[nodiscard]] double horizontal_step_m(const ViewParams& p, double d_m);
[[nodiscard]] double vertical_step_m(const ViewParams& p, double d_m);

/// One full step 4.1 from `start`. `prev_nu_y` = the previous step's nu_y, or nullptr on the first
/// step (then the camera heading's left vector, yaw start.yaw_rad + psi_cam, is the fallback).
ViewStep view_step(const NearestSource& surface, const ViewPose& start, const Eigen::Vector3d* prev_nu_y,
                   const SignRule& rule, const ViewParams& params);

}  // namespace saflip::core
