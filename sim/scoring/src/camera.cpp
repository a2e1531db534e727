#include "saflip/sim/scoring/camera.hpp"

#include <cmath>

namespace saflip::sim {

CameraFrame::CameraFrame(const CameraModel& cam, const core::ViewPose& body)
    : origin_m(body.p_map_m),
      forward(std::cos(body.yaw_rad + cam.yaw_in_body_rad), std::sin(body.yaw_rad + cam.yaw_in_body_rad), 0.0),
      left(-forward.y(), forward.x(), 0.0),
      up(0.0, 0.0, 1.0),
      tan_half_h(std::tan(0.5 * cam.hfov_rad)),
      tan_half_v(std::tan(0.5 * cam.vfov_rad)) {}

Eigen::Vector3d CameraFrame::ray(double u, double v) const {
  return forward - left * (u * tan_half_h) + up * (v * tan_half_v);
}

bool CameraFrame::in_frustum(const Eigen::Vector3d& p_map_m) const {
  const Eigen::Vector3d c = p_map_m - origin_m;
  const double x = c.dot(forward);
  if (!(x > 0.0)) {
    return false;
  }
  constexpr double kSlack = 1e-9;  // edge rays land exactly on the boundary
  return std::abs(c.dot(left)) <= (tan_half_h + kSlack) * x && std::abs(c.dot(up)) <= (tan_half_v + kSlack) * x;
}

std::vector<Eigen::Vector3d> image_footprint(const World& world, const CameraModel& cam, const core::ViewPose& body,
                                             int per_edge, double max_range_m) {
  const CameraFrame f(cam, body);
  std::vector<Eigen::Vector3d> out;
  if (per_edge < 1) {
    return out;
  }
  auto add = [&](double u, double v) {
    Ray r;
    r.origin_m = f.origin_m.cast<float>();
    const Eigen::Vector3d d = f.ray(u, v).normalized();
    r.direction = d.cast<float>();
    r.t_max = static_cast<float>(max_range_m);
    const RayHit h = world.cast(r);
    if (h.hit()) {
      out.push_back(f.origin_m + d * static_cast<double>(h.distance));
    }
  };
  for (int i = 0; i < per_edge; ++i) {
    add(-1.0 + 2.0 * i / per_edge, -1.0);  // bottom, left to right
  }
  for (int i = 0; i < per_edge; ++i) {
    add(1.0, -1.0 + 2.0 * i / per_edge);  // right, upward
  }
  for (int i = 0; i < per_edge; ++i) {
    add(1.0 - 2.0 * i / per_edge, 1.0);  // top, right to left
  }
  for (int i = 0; i < per_edge; ++i) {
    add(-1.0, 1.0 - 2.0 * i / per_edge);  // left, downward
  }
  return out;
}

}  // namespace saflip::sim
