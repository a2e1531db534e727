#include "saflip/sim/scoring/captures.hpp"

#include <cmath>

namespace saflip::sim {

bool CaptureDetector::reached(const core::ViewPose& true_pose, const core::ViewPose& reference) const {
  const double dp = (true_pose.p_map_m - reference.p_map_m).norm();
  const double dyaw = std::abs(core::wrap_pi(true_pose.yaw_rad - reference.yaw_rad));
  return dp <= tolerance_.position_m && dyaw <= tolerance_.yaw_rad;
}

bool CaptureDetector::update(std::int64_t t_ns, const core::ViewPose& true_pose, std::uint32_t reference_id,
                             const core::ViewPose& reference, int sweep) {
  if (done_.count(reference_id) != 0 || !reached(true_pose, reference)) {
    return false;
  }
  done_.insert(reference_id);
  captures_.push_back({reference_id, sweep, t_ns, true_pose, reference});
  return true;
}

}  // namespace saflip::sim
