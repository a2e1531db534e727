#pragma once
// Frame and convention conversions used once, at driver boundaries (DESIGN 3).
//
// saflip's world frame `map` is ENU and its body frame `base_link` is FLU. MAVLink speaks NED/FRD
// and DroneCAN FRD; drivers convert with these functions so that core never sees NED.
//
// Quaternion component orders differ between the three places a quaternion comes from:
//   - Eigen:    constructor Quaterniond(w, x, y, z); storage `coeffs()` is [x, y, z, w].
//   - MAVLink:  float q[4] = {w, x, y, z} (ATTITUDE_QUATERNION, ODOMETRY).
//   - DroneCAN: float orientation_xyzw[4] = {x, y, z, w} (uavcan.equipment.ahrs.Solution).
//
// All functions: no allocation, O(1), pure, callable from any thread.

#include <Eigen/Geometry>
#include <array>

namespace saflip::core {

// --- vectors ---------------------------------------------------------------------------------
/// NED (north, east, down) -> ENU (east, north, up). Its own inverse.
Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& v_ned);
/// ENU -> NED. Its own inverse.
Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& v_enu);
/// FRD (forward, right, down) body vector -> FLU (forward, left, up). Its own inverse.
Eigen::Vector3d frd_to_flu(const Eigen::Vector3d& v_frd);
/// FLU -> FRD. Its own inverse.
Eigen::Vector3d flu_to_frd(const Eigen::Vector3d& v_flu);

// --- orientations ----------------------------------------------------------------------------
/// Attitude of an FRD body in NED (q_ned_frd, as MAVLink/PX4 report it) -> attitude of the same
/// body as FLU in ENU (q_enu_flu, as saflip uses it).
Eigen::Quaterniond q_ned_frd_to_q_enu_flu(const Eigen::Quaterniond& q_ned_frd);
/// Inverse of q_ned_frd_to_q_enu_flu.
Eigen::Quaterniond q_enu_flu_to_q_ned_frd(const Eigen::Quaterniond& q_enu_flu);

// --- quaternion component orders -------------------------------------------------------------
/// MAVLink q[4] = {w, x, y, z} -> Eigen. The result is normalised; a zero quaternion becomes identity.
Eigen::Quaterniond quat_from_mavlink(const std::array<float, 4>& q_wxyz);
/// Eigen -> MAVLink q[4] = {w, x, y, z}.
std::array<float, 4> quat_to_mavlink(const Eigen::Quaterniond& q);
/// DroneCAN orientation_xyzw[4] = {x, y, z, w} -> Eigen. Normalised; zero becomes identity.
Eigen::Quaterniond quat_from_dronecan(const std::array<float, 4>& q_xyzw);
/// Eigen -> DroneCAN orientation_xyzw[4] = {x, y, z, w}.
std::array<float, 4> quat_to_dronecan(const Eigen::Quaterniond& q);

// --- yaw -------------------------------------------------------------------------------------
/// Wraps an angle to [-pi, pi). Finite input only; non-finite input is returned unchanged.
double wrap_pi(double angle_rad);
/// Wraps an angle to [0, 2 pi).
double wrap_two_pi(double angle_rad);
/// Heading in NED (clockwise from north) -> yaw in ENU (counter-clockwise from east), wrapped.
double yaw_ned_to_enu(double yaw_ned_rad);
/// Inverse of yaw_ned_to_enu.
double yaw_enu_to_ned(double yaw_enu_rad);
/// Yaw (rotation about up) of an orientation in ENU/FLU: heading of the body's x axis.
double yaw_of(const Eigen::Quaterniond& q_enu_flu);
/// Rotation about `up` by yaw_rad.
Eigen::Quaterniond quat_from_yaw(double yaw_rad);

}  // namespace saflip::core
