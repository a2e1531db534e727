#pragma once
// Pose and transform types (DESIGN 3). `T_a_b` takes coordinates in frame b to frame a.
// All operations: no allocation, O(1), callable from any thread.

#include <Eigen/Geometry>

#include "saflip/core/frames.hpp"

namespace saflip::core {

/// Rigid transform; T_map_base * p_base = p_map.
using Transform = Eigen::Isometry3d;

/// Full pose of base_link (FLU) in map (ENU).
struct Pose {
  Eigen::Vector3d p_map_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_map_base = Eigen::Quaterniond::Identity();

  /// T_map_base for this pose.
  [[nodiscard]] Transform transform() const {
    Transform t = Transform::Identity();
    t.linear() = q_map_base.normalized().toRotationMatrix();
    t.translation() = p_map_m;
    return t;
  }
  [[nodiscard]] double yaw_rad() const { return yaw_of(q_map_base); }
};

/// The planner's view pose: a position in map and a yaw; roll and pitch references are zero
/// (DESIGN 4.1).
struct ViewPose {
  Eigen::Vector3d p_map_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;

  [[nodiscard]] Pose to_pose() const { return Pose{p_map_m, quat_from_yaw(yaw_rad)}; }
  /// Unit vector of the body's x axis in map (horizontal).
  [[nodiscard]] Eigen::Vector3d heading() const;
  /// Unit vector of the body's y axis (left) in map (horizontal).
  [[nodiscard]] Eigen::Vector3d left() const;
};

inline Eigen::Vector3d ViewPose::heading() const {
  return {std::cos(yaw_rad), std::sin(yaw_rad), 0.0};
}
inline Eigen::Vector3d ViewPose::left() const {
  return {-std::sin(yaw_rad), std::cos(yaw_rad), 0.0};
}

/// Builds T_a_b from a translation and a rotation.
inline Transform make_transform(const Eigen::Vector3d& t_a_b, const Eigen::Quaterniond& q_a_b) {
  Transform t = Transform::Identity();
  t.linear() = q_a_b.normalized().toRotationMatrix();
  t.translation() = t_a_b;
  return t;
}

}  // namespace saflip::core
