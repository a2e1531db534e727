#include "saflip/core/frames.hpp"

#include <cmath>
#include <numbers>

namespace saflip::core {
namespace {

// ENU <- NED swaps the horizontal axes and flips z: a proper rotation of pi about (1,1,0)/sqrt 2.
const Eigen::Quaterniond& q_enu_ned() {
  static const Eigen::Quaterniond q(0.0, std::numbers::sqrt2 / 2.0, std::numbers::sqrt2 / 2.0, 0.0);
  return q;
}
// FRD <- FLU: a rotation of pi about x.
const Eigen::Quaterniond& q_frd_flu() {
  static const Eigen::Quaterniond q(0.0, 1.0, 0.0, 0.0);
  return q;
}

Eigen::Quaterniond normalised_or_identity(const Eigen::Quaterniond& q) {
  const double n = q.norm();
  if (!(n > 1e-12) || !std::isfinite(n)) {
    return Eigen::Quaterniond::Identity();
  }
  return Eigen::Quaterniond(q.coeffs() / n);
}

}  // namespace

Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& v_ned) {
  return {v_ned.y(), v_ned.x(), -v_ned.z()};
}
Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& v_enu) {
  return {v_enu.y(), v_enu.x(), -v_enu.z()};
}
Eigen::Vector3d frd_to_flu(const Eigen::Vector3d& v_frd) {
  return {v_frd.x(), -v_frd.y(), -v_frd.z()};
}
Eigen::Vector3d flu_to_frd(const Eigen::Vector3d& v_flu) {
  return {v_flu.x(), -v_flu.y(), -v_flu.z()};
}

Eigen::Quaterniond q_ned_frd_to_q_enu_flu(const Eigen::Quaterniond& q_ned_frd) {
  return (q_enu_ned() * q_ned_frd * q_frd_flu()).normalized();
}

Eigen::Quaterniond q_enu_flu_to_q_ned_frd(const Eigen::Quaterniond& q_enu_flu) {
  // Both fixed rotations are their own inverses (rotations by pi).
  return (q_enu_ned() * q_enu_flu * q_frd_flu()).normalized();
}

Eigen::Quaterniond quat_from_mavlink(const std::array<float, 4>& q_wxyz) {
  return normalised_or_identity(Eigen::Quaterniond(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3]));
}

std::array<float, 4> quat_to_mavlink(const Eigen::Quaterniond& q) {
  return {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
}

Eigen::Quaterniond quat_from_dronecan(const std::array<float, 4>& q_xyzw) {
  return normalised_or_identity(Eigen::Quaterniond(q_xyzw[3], q_xyzw[0], q_xyzw[1], q_xyzw[2]));
}

std::array<float, 4> quat_to_dronecan(const Eigen::Quaterniond& q) {
  return {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()), static_cast<float>(q.w())};
}

double wrap_pi(double angle_rad) {
  if (!std::isfinite(angle_rad)) {
    return angle_rad;
  }
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double a = std::fmod(angle_rad + std::numbers::pi, two_pi);
  if (a < 0.0) {
    a += two_pi;
  }
  return a - std::numbers::pi;
}

double wrap_two_pi(double angle_rad) {
  if (!std::isfinite(angle_rad)) {
    return angle_rad;
  }
  constexpr double two_pi = 2.0 * std::numbers::pi;
  double a = std::fmod(angle_rad, two_pi);
  if (a < 0.0) {
    a += two_pi;
  }
  return a;
}

double yaw_ned_to_enu(double yaw_ned_rad) {
  return wrap_pi(std::numbers::pi / 2.0 - yaw_ned_rad);
}
double yaw_enu_to_ned(double yaw_enu_rad) {
  return wrap_pi(std::numbers::pi / 2.0 - yaw_enu_rad);
}

double yaw_of(const Eigen::Quaterniond& q_enu_flu) {
  const Eigen::Vector3d x_map = q_enu_flu.normalized() * Eigen::Vector3d::UnitX();
  return std::atan2(x_map.y(), x_map.x());
}

Eigen::Quaterniond quat_from_yaw(double yaw_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
}

}  // namespace saflip::core
