#include "saflip/core/view_step.hpp"

#include <cmath>

#include "saflip/core/frames.hpp"

namespace saflip::core {
namespace {

const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();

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
  const Eigen::Vector3d to_target = rule.target_map_m - x_map_m;
  out.offset_h_m = frame.nu_y.dot(to_target);
  out.offset_v_m = frame.nu_z.dot(to_target);
  const double abs_h = std::abs(out.offset_h_m);
  const double abs_v = std::abs(out.offset_v_m);
  const double h_gate_m = rule.vertical_phase ? d_hov_m : d_hov_m / 2.0;
  if (abs_h > h_gate_m) {
    out.signs = Signs{sign_of(out.offset_h_m), 0};
  } else if (abs_v > d_vov_m / 2.0) {
    out.signs = Signs{0, sign_of(out.offset_v_m)};
  } else {
    out.signs = Signs{0, 0};
  }
  const double radius = rule.locality_radius_m > 0.0 ? rule.locality_radius_m : d_hov_m / 2.0;
  out.reached = (abs_h <= radius && abs_v <= radius) || (out.signs.h == 0 && out.signs.v == 0);
  const double depth_m = frame.nu_x.dot(to_target) - frame.d_m;
  if (rule.max_landmark_depth_m > 0.0 && depth_m > rule.max_landmark_depth_m) {
    out.signs = Signs{out.offset_h_m < 0.0 ? -1 : 1, 0};
    out.reached = false;
  }
  return out;
}

ViewStep view_step(const NearestSource& surface, const ViewPose& start, const Eigen::Vector3d* prev_nu_y,
                   const SignRule& rule, const ViewParams& params) {
  ViewStep step;
  step.start = start;
  const double camera_yaw = start.yaw_rad + params.camera_yaw_rad;
  const Eigen::Vector3d fallback =
      prev_nu_y != nullptr ? *prev_nu_y : Eigen::Vector3d(-std::sin(camera_yaw), std::cos(camera_yaw), 0.0);
  step.status = surface_frame(surface, start.p_map_m, fallback, step.frame);
  if (step.status != StepStatus::kOk) {
    step.ref = start;
    return step;
  }
  const SurfaceFrame& f = step.frame;
  step.d_hov_m = horizontal_step_m(params, f.d_m);
  step.d_vov_m = vertical_step_m(params, f.d_m);
  step.d_insp_m = f.d_m - params.d_view_m;
  step.decision = decide_signs(rule, start.p_map_m, f, step.d_hov_m, step.d_vov_m);
  const auto s_h = static_cast<double>(step.decision.signs.h);
  const auto s_v = static_cast<double>(step.decision.signs.v);
  step.ref.p_map_m = start.p_map_m + f.nu_x * step.d_insp_m + s_h * f.nu_y * step.d_hov_m + s_v * f.nu_z * step.d_vov_m;

  // Step 5: yaw toward the surface as seen from x_ref, not from x (the original code's shortcut).
  step.ref.yaw_rad = start.yaw_rad;
  step.yaw_kept = true;
  Eigen::Vector3d p_ref;
  if (nearest_point(surface, step.ref.p_map_m, p_ref)) {
    step.p_nn_ref_map_m = p_ref;
    const Eigen::Vector3d v = p_ref - step.ref.p_map_m;
    const double n = v.norm();
    if (n > kMinSurfaceDistance_m && std::hypot(v.x(), v.y()) >= kDegenerateCross * n) {
      step.ref.yaw_rad = wrap_pi(std::atan2(v.y(), v.x()) - params.camera_yaw_rad);
      step.yaw_kept = false;
    }
  }
  return step;
}

}  // namespace saflip::core
