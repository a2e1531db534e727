#include "saflip/core/cut_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace saflip::core {

double cut_clear_height_m(std::span<const Eigen::Vector3f> points_sensor, const Transform& T_map_sensor,
                          const Eigen::Vector2d& camera_xy_map_m, double heading_rad, const ViewParams& view,
                          double cut_z_m) {
  if (!T_map_sensor.matrix().allFinite() || !camera_xy_map_m.allFinite() || !std::isfinite(heading_rad) ||
      !std::isfinite(cut_z_m) || !(view.d_view_m > 0.0)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const Eigen::Matrix3f R = T_map_sensor.linear().cast<float>();
  const Eigen::Vector3f t = T_map_sensor.translation().cast<float>();
  const auto cut_z = static_cast<float>(cut_z_m);
  const Eigen::Vector2f c = camera_xy_map_m.cast<float>();
  const Eigen::Vector2f h(static_cast<float>(std::cos(heading_rad)), static_cast<float>(std::sin(heading_rad)));
  const auto tan_h = static_cast<float>(std::tan(view.hfov_rad / 2.0));
  const auto tan_v = static_cast<float>(std::tan(view.vfov_rad / 2.0));
  const auto d2 = static_cast<float>(view.d_view_m * view.d_view_m);
  float best = -std::numeric_limits<float>::infinity();
  for (const Eigen::Vector3f& p_sensor : points_sensor) {
    // Height first: the face above the cut, most of the scan, costs one row of the transform.
    const float z = R.row(2).dot(p_sensor) + t.z();
    if (!(z < cut_z)) {
      continue;  // NaN too
    }
    const Eigen::Vector2f r = (R.topRows<2>() * p_sensor + t.head<2>()) - c;
    const float forward = r.dot(h);
    const float side = h.x() * r.y() - h.y() * r.x();
    const float plan2 = forward * forward + side * side;
    if (!(forward > 0.0F) || std::abs(side) > forward * tan_h || !(plan2 < d2)) {
      continue;
    }
    // Clear when below the frustum's bottom plane or d_view away, whichever is lower.
    const float need = std::min(forward * tan_v, std::sqrt(d2 - plan2));
    best = std::max(best, z + need);
  }
  return static_cast<double>(best);
}

}  // namespace saflip::core
