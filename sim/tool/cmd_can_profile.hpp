#pragma once
// Motion profile of the simulated CAN IMU: keyframes of angular rate and specific force in body
// FLU, linearly interpolated, repeating with the period of the last keyframe. The profile is
// phase-locked to CLOCK_MONOTONIC (t mod period), so any receiver on the same machine can
// recompute what the device sent at a given time.

#include <Eigen/Core>

#include <string>
#include <vector>

namespace saflip::tool::can {

struct ProfileKey {
  double t_s = 0.0;
  Eigen::Vector3d omega_flu_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_flu_m_s2 = Eigen::Vector3d::Zero();
};

class ImuProfile {
 public:
  /// A gentle built-in loop (4 s) with distinct non-zero values on every axis.
  static ImuProfile builtin();
  /// CSV with header `t_s,omega_x,omega_y,omega_z,f_x,f_y,f_z`; t starts at 0, strictly increases,
  /// at least two rows, all finite. On error returns false and sets `error` ("file:line: ...").
  static bool load(const std::string& path, ImuProfile& out, std::string& error);

  /// Sample at CLOCK_MONOTONIC time t_ns.
  [[nodiscard]] ProfileKey at(std::int64_t t_ns) const;

 private:
  std::vector<ProfileKey> keys_;
};

}  // namespace saflip::tool::can
