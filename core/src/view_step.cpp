#include "saflip/core/view_step.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "saflip/core/frames.hpp"

namespace saflip::core {
namespace {

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();
// Below this height gain per metre along nu_z (a surface steeper than 60 deg from the vertical),
// the landmark's height is no longer a sweep direction on the face.
constexpr double kMinClimbPerMetre = 0.5;

int sign_of(double v) {
  return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0);
}
int clamp_sign(int s) {
  return s > 0 ? 1 : (s < 0 ? -1 : 0);
}

bool nearest_point(const NearestSource& surface, const Eigen::Vector3d& x, Eigen::Vector3d& p_out) {
  Eigen::Vector3f p;
  if (!surface.nearest(x.cast<float>(), p)) {
    return false;
  }
  p_out = p.cast<double>();
  return true;
}

// A unit vector orthogonal to nu_x taken from `hint`; if the hint is parallel to nu_x too, any
// horizontal unit vector (nu_x is then vertical, so every horizontal vector is orthogonal).
Eigen::Vector3d orthogonal_unit(const Eigen::Vector3d& nu_x, const Eigen::Vector3d& hint) {
  Eigen::Vector3d v = hint - nu_x * nu_x.dot(hint);
  const double n = v.norm();
  if (n > kDegenerateCross && std::isfinite(n)) {
    return v / n;
  }
  return Eigen::Vector3d::UnitY();
}

// sin(50 deg): the flattest face whose level distance sets the horizontal step (view_step).
constexpr double kMinLevelOfNuX = 0.766;

// cos 45 deg: the widest angle between a span probe's way to its nearest point and the way to the
// nearest point from x at which the probe still sees the same face (span_normal).
constexpr double kMinProbeCos = 0.7071;
// cos 25 deg: a probe's way to its nearest point at most this steep still looks level.
constexpr double kMinProbeLevel = 0.9;

// Shortest chord, as a fraction of the span, whose direction span_normal trusts.
constexpr double kMinChordOfSpan = 0.25;

// The horizontal direction the camera should face from x: toward the face, square to the chord
// between the surface points nearest to x -+ span/2 along the face (left of the view); the
// direction to the nearest point `to_nearest` itself when the span is 0, a probe finds nothing,
// or the chord is degenerate or points away from the face.
Eigen::Vector2d span_normal(const NearestSource& surface, const Eigen::Vector3d& x, const Eigen::Vector3d& to_nearest,
                            double span_m) {
  Eigen::Vector2d direct(to_nearest.x(), to_nearest.y());  // not const: returned by move
  if (!(span_m > 0.0)) {
    return direct;
  }
  const Eigen::Vector2d left = Eigen::Vector2d(-direct.y(), direct.x()).normalized() * (0.5 * span_m);
  const Eigen::Vector3d offset(left.x(), left.y(), 0.0);
  Eigen::Vector3d p_left;
  Eigen::Vector3d p_right;
  if (!nearest_point(surface, x + offset, p_left) || !nearest_point(surface, x - offset, p_right)) {
    return direct;
  }
  // A probe must find the face in view, not a face across an internal corner: that one lies
  // square to it, and the chord to it turned the camera toward the corner a span early.
  const double min_cos = kMinProbeCos * direct.norm();
  const Eigen::Vector3d to_left = p_left - (x + offset);
  const Eigen::Vector3d to_right = p_right - (x - offset);
  const Eigen::Vector2d left_xy(to_left.x(), to_left.y());
  const Eigen::Vector2d right_xy(to_right.x(), to_right.y());
  // Only a probe that looks mostly level says which face it found: one whose nearest point lies
  // steeply below (a crest, a berm) has no horizontal direction to speak of.
  auto across_corner = [&](const Eigen::Vector2d& xy, const Eigen::Vector3d& v) {
    return xy.norm() >= kMinProbeLevel * v.norm() && !(xy.dot(direct) >= min_cos * xy.norm());
  };
  if (across_corner(left_xy, to_left) || across_corner(right_xy, to_right)) {
    return direct;
  }
  const Eigen::Vector2d chord(p_left.x() - p_right.x(), p_left.y() - p_right.y());
  // The chord runs right to left; the face lies to its right-hand side, away from the vehicle.
  const Eigen::Vector2d normal(chord.y(), -chord.x());
  const double len = normal.norm();
  // Both probes must find points a fair part of the span apart: at an external corner both find
  // the corner's edge, and the chord between two LiDAR points a few centimetres apart there points
  // anywhere - it turned the camera to 114 deg, past the corner toward the face behind it at 57 m,
  // and the next step was vetoed for its length.
  if (!(len >= kMinChordOfSpan * span_m) || !(normal.dot(direct) > 0.0)) {
    return direct;
  }
  return normal / len;
}

// A horizontal step holds the sweep's height. On a leaning face d_view along nu'_x also moves the
// reference up or down (on a 60 deg face a 1 m distance error moves it 0.5 m): over a sweep of a
// rough, receded pit face the height drifted by 1.5 m, the next climb then found its target within
// half a step and did not climb, and adjacent sweeps ended up 0.3 m and 5 m apart instead of one
// vertical step. The reference slides back to the sweep's height along the face (nu'_z, square to
// the direction `nu_face` to its nearest point, so the distance stays d_view), by at most `max_m`
// per step; facing a floor or a ceiling (nu'_z flatter than kMinClimbPerMetre) it stays.
void hold_sweep_height(const Eigen::Vector3d& nu_face, double z_m, double max_m, Eigen::Vector3d& ref_m) {
  const Eigen::Vector3d cross = kUp.cross(nu_face);
  const double cross_norm = cross.norm();
  if (!(cross_norm >= kDegenerateCross)) {
    return;
  }
  const Eigen::Vector3d nu_z = nu_face.cross(cross / cross_norm);
  if (!(nu_z.z() >= kMinClimbPerMetre)) {
    return;
  }
  const double along_m = std::clamp((z_m - ref_m.z()) / nu_z.z(), -max_m, max_m);
  ref_m += nu_z * along_m;
}

// The height a toward-target rule aims at: the target's, or the lowest a view pose may take when
// the target is below it (no step goes lower, so the landmark is reached there).
double aimed_z_m(const SignRule& rule) {
  return std::max(rule.target_map_m.z(), rule.min_z_m);
}

// How far a view step may move the point the camera aims at, d_view ahead of it, in horizontal
// steps: a straight face moves it one step; this leaves room for a concave face (radius >= 3
// d_view) and a rough face's jitter, and keeps consecutive images overlapping by about
// gamma_H - 0.1 where the face turns under the camera.
constexpr double kMaxAimShiftSteps = 1.5;
constexpr double kTurnAimShiftSteps = 0.75;
constexpr double kMinStepFraction = 0.25;
// A turn back by less than this (1 deg) is the face's jitter, not a turn.
constexpr double kTurnBackTolerance_rad = 0.01745;

Eigen::Vector2d aim_point(const Eigen::Vector3d& p, double camera_yaw_rad, double d_m) {
  return {p.x() + d_m * std::cos(camera_yaw_rad), p.y() + d_m * std::sin(camera_yaw_rad)};
}

// How far the aim of a camera at p, heading `camera_yaw_rad`, lies across the image from `aim0`,
// the aim of the camera heading `cam0_rad` (square to that heading: moving toward the face only
// scales the image).
double aim_across_m(const Eigen::Vector3d& p, double camera_yaw_rad, double d_m, const Eigen::Vector2d& aim0,
                    double cam0_rad) {
  const Eigen::Vector2d left(-std::sin(cam0_rad), std::cos(cam0_rad));
  return std::abs(left.dot(aim_point(p, camera_yaw_rad, d_m) - aim0));
}

// The camera yaw between `from_rad` and `to_rad` (the short way) nearest to `to_rad` at which the
// aim from p stays within `max_m` across the image of `aim0` (bisection; it grows with the turn
// up to 90 deg, as far as any one step turns).
double limit_yaw(const Eigen::Vector3d& p, double from_rad, double to_rad, double d_m, const Eigen::Vector2d& aim0,
                 double max_m) {
  if (!(aim_across_m(p, to_rad, d_m, aim0, from_rad) > max_m)) {
    return to_rad;
  }
  const double turn = wrap_pi(to_rad - from_rad);
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 20; ++i) {
    const double mid = 0.5 * (lo + hi);
    (aim_across_m(p, from_rad + mid * turn, d_m, aim0, from_rad) > max_m ? hi : lo) = mid;
  }
  return from_rad + lo * turn;
}

}  // namespace

const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::kOk:
      return "ok";
    case StepStatus::kNoSurface:
      return "no_surface";
    case StepStatus::kOnSurface:
      return "on_surface";
  }
  return "unknown";
}

StepStatus surface_frame(const NearestSource& surface, const Eigen::Vector3d& x_map_m,
                         const Eigen::Vector3d& fallback_nu_y, SurfaceFrame& out) {
  Eigen::Vector3d p_nn;
  if (!nearest_point(surface, x_map_m, p_nn)) {
    return StepStatus::kNoSurface;
  }
  const Eigen::Vector3d delta = p_nn - x_map_m;
  const double d = delta.norm();
  if (!(d > kMinSurfaceDistance_m)) {
    return StepStatus::kOnSurface;
  }
  out.p_nn_map_m = p_nn;
  out.d_m = d;
  out.nu_x = delta / d;
  const Eigen::Vector3d cross = kUp.cross(out.nu_x);
  const double cross_norm = cross.norm();
  if (cross_norm < kDegenerateCross) {
    out.nu_y = orthogonal_unit(out.nu_x, fallback_nu_y);
    out.nu_y_kept = true;
  } else {
    out.nu_y = cross / cross_norm;
    out.nu_y_kept = false;
  }
  out.nu_z = out.nu_x.cross(out.nu_y);
  return StepStatus::kOk;
}

StepStatus surface_frame_paper(const NearestSource& surface, const Eigen::Vector3d& x_map_m,
                               const Eigen::Vector3d& fallback_nu_y, SurfaceFrame& out) {
  const StepStatus status = surface_frame(surface, x_map_m, fallback_nu_y, out);
  if (status == StepStatus::kOk && !out.nu_y_kept) {
    out.nu_y = kUp.cross(out.nu_x);
    out.nu_z = out.nu_x.cross(out.nu_y);
  }
  return status;
}

double horizontal_step_m(const ViewParams& p, double d_m) {
  return 2.0 * std::tan(p.hfov_rad / 2.0) * d_m * (1.0 - p.gamma_h);
}

double vertical_step_m(const ViewParams& p, double d_m) {
  return 2.0 * std::tan(p.vfov_rad / 2.0) * d_m * (1.0 - p.gamma_v);
}

SignDecision decide_signs(const SignRule& rule, const Eigen::Vector3d& x_map_m, const SurfaceFrame& frame,
                          double d_hov_m, double d_vov_m) {
  SignDecision out;
  if (rule.kind == SignRule::Kind::kFixed) {
    out.signs = Signs{clamp_sign(rule.fixed.h), clamp_sign(rule.fixed.v)};
    return out;
  }
  const Eigen::Vector3d to_target_raw = rule.target_map_m - x_map_m;
  if (rule.paper) {
    out.offset_h_m = frame.nu_y.dot(to_target_raw);
    out.offset_v_m = frame.nu_z.dot(to_target_raw);
    const double abs_h = std::abs(out.offset_h_m);
    const double abs_v = std::abs(out.offset_v_m);
    if (abs_h > d_hov_m / 2.0) {
      out.signs = Signs{sign_of(out.offset_h_m), 0};
    } else if (abs_v > d_vov_m / 2.0) {
      out.signs = Signs{0, sign_of(out.offset_v_m)};
    } else {
      out.signs = Signs{0, 0};
    }
    const bool by_default = !(rule.locality_radius_m > 0.0);
    const double radius_h = by_default ? d_hov_m / 2.0 : rule.locality_radius_m;
    const double radius_v = by_default ? d_vov_m / 2.0 : rule.locality_radius_m;
    out.reached = (abs_h <= radius_h && abs_v <= radius_v) || (out.signs.h == 0 && out.signs.v == 0);
    return out;
  }
  const Eigen::Vector3d to_target(to_target_raw.x(), to_target_raw.y(), aimed_z_m(rule) - x_map_m.z());
  out.offset_h_m = (frame.has_face_left ? frame.face_left : frame.nu_y).dot(to_target);
  // On a face leaning back (a 70 deg bench face) nu_z leans into the rock, so nu_z.(W - x) also
  // counts part of the landmark's depth: a face receded 8 m moved the row 2.7 m up, and the bench
  // crests, where nu_z jumps, made the switch bob up and down for minutes. Recession is horizontal,
  // so the climb along nu_z that reaches the landmark's height is depth-free; it equals DESIGN
  // 4.4's nu_z.(W - x) on a vertical face. Facing floor or ceiling, only the tangent plane is left.
  out.offset_v_m = frame.nu_z.z() >= kMinClimbPerMetre ? to_target.z() / frame.nu_z.z() : frame.nu_z.dot(to_target);
  const bool h_crossed =
      rule.h_direction != 0 && sign_of(out.offset_h_m) == -rule.h_direction && std::abs(out.offset_h_m) <= d_hov_m;
  const bool v_crossed =
      rule.v_direction != 0 && sign_of(out.offset_v_m) == -rule.v_direction && std::abs(out.offset_v_m) <= d_vov_m;
  const double abs_h = h_crossed ? 0.0 : std::abs(out.offset_h_m);
  const double abs_v = v_crossed ? 0.0 : std::abs(out.offset_v_m);
  const double h_gate_m = rule.vertical_phase ? d_hov_m : d_hov_m / 2.0;
  if (abs_h > h_gate_m) {
    out.signs = Signs{sign_of(out.offset_h_m), 0};
  } else if (abs_v > d_vov_m / 2.0) {
    out.signs = Signs{0, sign_of(out.offset_v_m)};
  } else {
    out.signs = Signs{0, 0};
  }
  // The default radius is half a step on each axis: half a horizontal step vertically as well
  // would end a vertical switch up to one vertical step short of the landmark's row.
  const bool by_default = !(rule.locality_radius_m > 0.0);
  const double radius_h = by_default ? d_hov_m / 2.0 : rule.locality_radius_m;
  const double radius_v = by_default ? d_vov_m / 2.0 : rule.locality_radius_m;
  out.reached = (abs_h <= radius_h && abs_v <= radius_v) || (out.signs.h == 0 && out.signs.v == 0);
  const double depth_m = frame.nu_x.dot(to_target) - frame.d_m;
  if (rule.max_landmark_depth_m > 0.0 && depth_m > rule.max_landmark_depth_m) {
    // Round a corner the nearest point's own frame says which way the face turns; a face span's
    // direction averages the two faces and sent the vehicle back from the corner line.
    const double h_nn = frame.nu_y.dot(to_target);
    const bool at_the_corner_line = std::abs(h_nn) <= d_hov_m / 2.0 && rule.sweep_h != 0;
    out.signs = Signs{at_the_corner_line ? clamp_sign(rule.sweep_h) : (h_nn < 0.0 ? -1 : 1), 0};
    out.reached = false;
  }
  return out;
}

namespace {

// Steps 4-5 for the signs `signs`: x_ref, the distance at the reference and the yaw, into `step`
// (whose frame and step lengths are set).
void place_ref(const NearestSource& surface, const ViewPose& start, const Signs& signs, double h_fraction,
               const SignRule& rule, const ViewParams& params, ViewStep& step) {
  const bool paper = params.rule == StepRule::kPaper;
  const double face_span_m = paper ? 0.0 : params.face_span_m;
  const SurfaceFrame& f = step.frame;
  const double s_h = h_fraction * static_cast<double>(signs.h);
  const auto s_v = static_cast<double>(signs.v);
  step.ref.p_map_m = start.p_map_m + f.nu_x * step.d_insp_m + s_h * f.nu_y * step.d_hov_m + s_v * f.nu_z * step.d_vov_m;
  if (!paper && step.ref.p_map_m.z() < rule.min_z_m) {
    step.ref.p_map_m.z() = rule.min_z_m;
  }

  // Step 5: yaw toward the surface as seen from x_ref, not from x (the original code's shortcut).
  step.ref.yaw_rad = start.yaw_rad;
  step.yaw_kept = true;
  Eigen::Vector3d p_ref;
  if (nearest_point(surface, step.ref.p_map_m, p_ref)) {
    step.p_nn_ref_map_m = p_ref;
    const Eigen::Vector3d v = p_ref - step.ref.p_map_m;
    const double n = v.norm();
    step.d_ref_m = n;
    if (params.distance_at_ref && !paper && n > kMinSurfaceDistance_m) {
      step.ref.p_map_m = p_ref - v * (params.d_view_m / n);
      if (rule.kind == SignRule::Kind::kTowardTarget && signs.v == 0 && signs.h != 0) {
        hold_sweep_height(v / n, aimed_z_m(rule), 0.5 * step.d_vov_m, step.ref.p_map_m);
      }
    }
    if (!paper && step.ref.p_map_m.z() < rule.min_z_m) {
      step.ref.p_map_m.z() = rule.min_z_m;
    }
    if (n > kMinSurfaceDistance_m && std::hypot(v.x(), v.y()) >= kDegenerateCross * n) {
      const Eigen::Vector2d toward = span_normal(surface, step.ref.p_map_m, v, face_span_m);
      step.ref.yaw_rad = wrap_pi(std::atan2(toward.y(), toward.x()) - params.camera_yaw_rad);
      step.yaw_kept = false;
    }
  }
}

}  // namespace

ViewStep view_step(const NearestSource& surface, const ViewPose& start, const Eigen::Vector3d* prev_nu_y,
                   const SignRule& rule, const ViewParams& params) {
  ViewStep step;
  step.start = start;
  const double camera_yaw = start.yaw_rad + params.camera_yaw_rad;
  const Eigen::Vector3d fallback =
      prev_nu_y != nullptr ? *prev_nu_y : Eigen::Vector3d(-std::sin(camera_yaw), std::cos(camera_yaw), 0.0);
  const bool paper = params.rule == StepRule::kPaper;
  step.status = paper ? surface_frame_paper(surface, start.p_map_m, fallback, step.frame)
                      : surface_frame(surface, start.p_map_m, fallback, step.frame);
  if (step.status != StepStatus::kOk) {
    step.ref = start;
    return step;
  }
  const double face_span_m = paper ? 0.0 : params.face_span_m;
  if (face_span_m > 0.0 && !step.frame.nu_y_kept) {
    const Eigen::Vector2d n = span_normal(surface, start.p_map_m, step.frame.p_nn_map_m - start.p_map_m, face_span_m);
    step.frame.face_left = Eigen::Vector3d(-n.y(), n.x(), 0.0).normalized();
    step.frame.has_face_left = true;
  }
  const SurfaceFrame& f = step.frame;
  // The camera looks level, so on a face leaning back its image centre meets the face at the
  // level distance d / |nu_x,xy|, not at d, and the image is that much wider: a 55 deg face at
  // d = 20 m is 24.4 m away level, and steps of d_hov at d overlapped 0.86 for gamma_H 0.8. The
  // mean over the image's rows of the width kept is exactly that of the centre row (the rows are
  // even in tan(elevation)). Bounded at a 50 deg face: a nearest point steeply below (a crest or
  // a floor's edge) says nothing about where the image centre lands.
  const double level_m = paper || !params.hov_at_level_distance
                             ? f.d_m
                             : f.d_m / std::max(std::hypot(f.nu_x.x(), f.nu_x.y()), kMinLevelOfNuX);
  step.d_hov_m = horizontal_step_m(params, level_m);
  step.d_vov_m = vertical_step_m(params, f.d_m);
  step.d_insp_m = f.d_m - params.d_view_m;
  step.decision = decide_signs(rule, start.p_map_m, f, step.d_hov_m, step.d_vov_m);
  place_ref(surface, start, step.decision.signs, 1.0, rule, params, step);
  if (!paper && params.limit_image_shift && step.decision.signs.h != 0 && !step.yaw_kept) {
    // Where the face turns under the camera faster than a step can follow (an internal corner,
    // the face ahead met square), the step goes as far as it can without turning more, and where
    // that is nowhere it turns in place toward the heading the whole step would take, by at most
    // kTurnAimShiftSteps: translating and turning together moved the aim three steps at once, and
    // the images across the corner overlapped by 0.35.
    const double cam0 = start.yaw_rad + params.camera_yaw_rad;
    const Eigen::Vector2d aim0 = aim_point(start.p_map_m, cam0, params.d_view_m);
    const double max_m = kMaxAimShiftSteps * step.d_hov_m;
    // Turning in place, a step that turns back does not fit either (SignRule::turn_direction).
    auto fits = [&](const ViewStep& s) {
      if (s.yaw_kept) {
        return true;
      }
      const double cam = s.ref.yaw_rad + params.camera_yaw_rad;
      const bool turns_back =
          rule.turn_direction != 0 && rule.turn_direction * wrap_pi(cam - cam0) < -kTurnBackTolerance_rad;
      return !turns_back && !(aim_across_m(s.ref.p_map_m, cam, params.d_view_m, aim0, cam0) > max_m);
    };
    if (!fits(step)) {
      const double cam_full = step.ref.yaw_rad + params.camera_yaw_rad;
      ViewStep trial = step;
      ViewStep best = step;
      double lo = 0.0;
      double hi = 1.0;
      for (int i = 0; i < 4; ++i) {
        const double mid = 0.5 * (lo + hi);
        place_ref(surface, start, step.decision.signs, mid, rule, params, trial);
        if (fits(trial)) {
          lo = mid;
          best = trial;
        } else {
          hi = mid;
        }
      }
      if (lo >= kMinStepFraction) {  // lo > 0 only when a fraction fitted
        step = best;
      } else {
        place_ref(surface, start, step.decision.signs, 0.0, rule, params, step);
        step.yaw_kept = false;
        double toward_rad = cam_full;
        const double turn_rad = wrap_pi(cam_full - cam0);
        if (rule.turn_direction != 0 && (turn_rad > 0.0 ? 1 : -1) != rule.turn_direction) {
          toward_rad = cam0 + rule.turn_direction * (std::numbers::pi / 2.0);
        }
        const double cam_rad =
            limit_yaw(step.ref.p_map_m, cam0, toward_rad, params.d_view_m, aim0, kTurnAimShiftSteps * step.d_hov_m);
        step.ref.yaw_rad = wrap_pi(cam_rad - params.camera_yaw_rad);
        const double turned_rad = wrap_pi(cam_rad - cam0);
        step.turn_sign = turned_rad > 0.0 ? 1 : (turned_rad < 0.0 ? -1 : 0);
        step.turned_in_place = true;
      }
      // A landmark drawn in the corner itself lies d_view or more along both faces from any view
      // pose that keeps d_view to both: its tangential offsets never fall within a step. Turning
      // in the corner, the camera that looks straight at it has reached it.
      if (step.turned_in_place && rule.kind == SignRule::Kind::kTowardTarget && !step.decision.reached) {
        const double cam = step.ref.yaw_rad + params.camera_yaw_rad;
        const Eigen::Vector3d to = rule.target_map_m - step.ref.p_map_m;
        const double along_m = std::cos(cam) * to.x() + std::sin(cam) * to.y();
        const double across_m = -std::sin(cam) * to.x() + std::cos(cam) * to.y();
        step.decision.reached = along_m > 0.0 && std::abs(across_m) <= step.d_hov_m / 2.0 &&
                                std::abs(aimed_z_m(rule) - step.ref.p_map_m.z()) <= step.d_vov_m / 2.0;
      }
    }
  }
  return step;
}

}  // namespace saflip::core
