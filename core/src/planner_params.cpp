#include "saflip/core/planner_params.hpp"

#include <algorithm>
#include <cmath>

namespace saflip::core {
namespace {

bool finite_positive(double v) {
  return std::isfinite(v) && v > 0.0;
}
bool in_open_unit(double v) {
  return std::isfinite(v) && v > 0.0 && v < 1.0;
}

// On the segment a-b (within a tolerance scaled to its length)?
bool on_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const Eigen::Vector2d ap = p - a;
  const double cross = ab.x() * ap.y() - ab.y() * ap.x();
  const double len2 = ab.squaredNorm();
  if (std::abs(cross) > 1e-9 * std::max(len2, 1.0)) {
    return false;
  }
  const double t = ab.dot(ap);
  return t >= 0.0 && t <= len2;
}

}  // namespace

bool Geofence::contains(const Eigen::Vector3d& p_map_m) const {
  if (!(p_map_m.z() >= z_min_m && p_map_m.z() <= z_max_m)) {
    return false;
  }
  if (vertex_count == 0) {
    return true;
  }
  const std::uint32_t n = vertex_count < kMaxVertices ? vertex_count : kMaxVertices;
  const Eigen::Vector2d p = p_map_m.head<2>();
  bool inside = false;
  for (std::uint32_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = vertices_map_m[i];
    const Eigen::Vector2d& b = vertices_map_m[j];
    if (on_segment(p, a, b)) {
      return true;
    }
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x_cross) {
        inside = !inside;
      }
    }
  }
  return inside;
}

ParamsCheck check(const PlannerParams& p) {
  const ViewParams& v = p.view;
  const SafetyParams& s = p.safety;
  if (!finite_positive(s.clearance_min_m) || !finite_positive(s.step_max_m) || s.lidar_max_age_ns <= 0 ||
      s.imu_max_age_ns <= 0 || s.pose_max_age_ns <= 0 || s.hold_timeout_ns <= 0 ||
      !(s.geofence.z_min_m < s.geofence.z_max_m) || s.geofence.vertex_count > Geofence::kMaxVertices ||
      (s.geofence.vertex_count > 0 && s.geofence.vertex_count < 3) || !std::isfinite(s.geofence.z_min_m) ||
      !std::isfinite(s.geofence.z_max_m)) {
    return ParamsCheck::kBadSafety;
  }
  for (std::uint32_t i = 0; i < s.geofence.vertex_count; ++i) {
    if (!s.geofence.vertices_map_m[i].allFinite()) {
      return ParamsCheck::kBadSafety;
    }
  }
  if (!std::isfinite(v.d_view_m) || !(v.d_view_m > s.clearance_min_m)) {
    return ParamsCheck::kBadViewDistance;
  }
  constexpr double pi = std::numbers::pi;
  if (!(v.hfov_rad > 0.0 && v.hfov_rad < pi) || !(v.vfov_rad > 0.0 && v.vfov_rad < pi)) {
    return ParamsCheck::kBadFov;
  }
  if (!in_open_unit(v.gamma_h) || !in_open_unit(v.gamma_v)) {
    return ParamsCheck::kBadOverlap;
  }
  if (v.horizon < 1 || v.horizon > kMaxHorizon) {
    return ParamsCheck::kBadHorizon;
  }
  if (!std::isfinite(v.camera_yaw_rad) || !(v.face_span_m >= 0.0 && v.face_span_m <= v.d_view_m * 10.0)) {
    return ParamsCheck::kBadFov;
  }
  const FilterParams& f = p.filter;
  if (!(f.margin_rad >= 0.0) || !(v.hfov_rad / 2.0 + f.margin_rad < pi / 2.0) ||
      !(v.vfov_rad / 2.0 + f.margin_rad < pi / 2.0) || !(f.range_min_m >= 0.0) || !(f.range_min_m < f.range_max_m) ||
      !std::isfinite(f.range_max_m) || !(f.ground_band_m >= 0.0) || !std::isfinite(f.ground_band_m) ||
      !(f.floor_slope_max_rad >= 0.0 && f.floor_slope_max_rad < pi / 2.0) || !(f.floor_min_below_m >= 0.0) ||
      !std::isfinite(f.floor_min_below_m) || !(f.ahead_rad >= 0.0 && f.ahead_rad <= pi / 2.0)) {
    return ParamsCheck::kBadFilter;
  }
  const MissionParams& m = p.mission;
  if (!(m.locality_radius_m >= 0.0) || !std::isfinite(m.locality_radius_m) || !finite_positive(m.return_tolerance_m)) {
    return ParamsCheck::kBadMission;
  }
  return ParamsCheck::kOk;
}

const char* to_string(ParamsCheck c) {
  switch (c) {
    case ParamsCheck::kOk:
      return "ok";
    case ParamsCheck::kBadViewDistance:
      return "d_view must be finite and greater than clearance_min";
    case ParamsCheck::kBadFov:
      return "fields of view must lie in (0, 180) deg and camera yaw be finite";
    case ParamsCheck::kBadOverlap:
      return "overlaps gamma_h, gamma_v must lie in (0, 1)";
    case ParamsCheck::kBadHorizon:
      return "horizon N must lie in 1..64";
    case ParamsCheck::kBadFilter:
      return "filter: margin >= 0, half-angles + margin < 90 deg, 0 <= range_min < range_max, ground band >= 0, floor "
             "slope in [0, 90) deg, floor depth >= 0, ahead in [0, 90] deg";
    case ParamsCheck::kBadMission:
      return "mission: locality radius >= 0, return tolerance > 0";
    case ParamsCheck::kBadSafety:
      return "safety: clearance, step_max, ages and hold timeout > 0; finite z_min < z_max; geofence 0 or 3..32 finite "
             "vertices";
  }
  return "unknown";
}

}  // namespace saflip::core
