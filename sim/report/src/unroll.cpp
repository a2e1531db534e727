#include <algorithm>
#include <cmath>
#include <cstdio>

#include "saflip/sim/report/report.hpp"

namespace saflip::sim {

FaceUnroller::FaceUnroller(std::vector<Eigen::Vector2d> axis_xy_m) : axis_(std::move(axis_xy_m)) {
  cumulative_.reserve(axis_.size());
  double s = 0.0;
  for (std::size_t i = 0; i < axis_.size(); ++i) {
    if (i > 0) {
      s += (axis_[i] - axis_[i - 1]).norm();
    }
    cumulative_.push_back(s);
  }
}

Eigen::Vector2d FaceUnroller::unroll(const Eigen::Vector3d& p) const {
  const Eigen::Vector2d q = p.head<2>();
  if (axis_.empty()) {
    return {q.x(), p.z()};
  }
  if (axis_.size() == 1) {
    return {(q - axis_[0]).norm(), p.z()};
  }
  double best_d = std::numeric_limits<double>::infinity();
  double best_s = 0.0;
  for (std::size_t i = 0; i + 1 < axis_.size(); ++i) {
    const Eigen::Vector2d ab = axis_[i + 1] - axis_[i];
    const double len2 = ab.squaredNorm();
    double t = len2 > 0.0 ? (q - axis_[i]).dot(ab) / len2 : 0.0;
    // The first and last segments extend beyond the ends, so footprints past them keep going.
    if (i > 0) {
      t = std::max(t, 0.0);
    }
    if (i + 2 < axis_.size()) {
      t = std::min(t, 1.0);
    }
    const double d = (axis_[i] + ab * t - q).norm();
    if (d < best_d) {
      best_d = d;
      best_s = cumulative_[i] + t * std::sqrt(len2);
    }
  }
  return {best_s, p.z()};
}

std::string error_colour(std::optional<double> error_m) {
  if (!error_m || !std::isfinite(*error_m)) {
    return "#9e9e9e";
  }
  // Stops: green (26,152,80) at 0, yellow (254,224,139) at 0.75, red (215,48,39) at 1.5.
  const double f = std::clamp(*error_m / 1.5, 0.0, 1.0);
  const double a[3] = {26, 152, 80}, m[3] = {254, 224, 139}, b[3] = {215, 48, 39};
  double c[3];
  for (int i = 0; i < 3; ++i) {
    c[i] = f < 0.5 ? a[i] + (m[i] - a[i]) * (f / 0.5) : m[i] + (b[i] - m[i]) * ((f - 0.5) / 0.5);
  }
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<unsigned>(std::lround(c[0])),
                static_cast<unsigned>(std::lround(c[1])), static_cast<unsigned>(std::lround(c[2])));
  return buf;
}

}  // namespace saflip::sim
