#pragma once
// Pose source interface (DESIGN 5, 6): the autopilot's estimate of base_link in map, already in
// ENU/FLU (a MAVLink driver converts from NED/FRD with core/frames.hpp before it gets here; the
// simulator hands over its vehicle's noisy estimate).

#include <cstdint>

#include "saflip/core/pose.hpp"

namespace saflip::hal {

struct PoseEstimate {
  std::int64_t t_ns = 0;  // CLOCK_MONOTONIC time the estimate is valid at
  core::Pose pose{};      // T_map_base
  Eigen::Vector3d v_map_m_s = Eigen::Vector3d::Zero();
  bool valid = false;
  // Changes when the estimator's solution jumps (MAVLink ODOMETRY reset_counter, or a jump the
  // driver detected): a reference planned from an estimate of an older epoch must not be sent.
  std::uint32_t reset_epoch = 0;
};

class PoseSource {
 public:
  virtual ~PoseSource() = default;
  /// Newest estimate received so far; false until there is one. Non-blocking, no allocation,
  /// O(1); real-time thread.
  virtual bool latest(PoseEstimate& out) = 0;
};

}  // namespace saflip::hal
