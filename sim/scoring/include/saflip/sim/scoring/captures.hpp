#pragma once
// Captures (DESIGN 7.1): a view pose counts as an image when the vehicle actually reached it -
// true position within 0.5 m and true yaw within 5 degrees. The image is taken from the TRUE pose
// at that moment, which is what every overlap and distance metric then uses.
//
// Host code: update() allocates when it records a capture; one thread.

#include <cstdint>
#include <numbers>
#include <unordered_set>
#include <vector>

#include "saflip/core/pose.hpp"

namespace saflip::sim {

struct CaptureTolerance {
  double position_m = 0.5;
  double yaw_rad = 5.0 * std::numbers::pi / 180.0;
};

struct Capture {
  std::uint32_t reference_id = 0;  // which view pose (the planner's reference counter)
  int sweep = 0;                   // mission sweep (row) the view pose belongs to; < 0: none
                                   // (transit, vertical overlap switch): no overlap pairs
  std::int64_t t_ns = 0;
  core::ViewPose pose;       // true vehicle pose when the image was taken
  core::ViewPose reference;  // the view pose it was aiming for
};

class CaptureDetector {
 public:
  explicit CaptureDetector(CaptureTolerance tolerance = {}) : tolerance_(tolerance) {}

  /// Feeds one simulation step: the true pose and the view pose currently commanded. Records a
  /// capture the first time a reference id is reached; returns true on that step. O(1) average.
  bool update(std::int64_t t_ns, const core::ViewPose& true_pose, std::uint32_t reference_id,
              const core::ViewPose& reference, int sweep);

  [[nodiscard]] const std::vector<Capture>& captures() const { return captures_; }
  /// True when `true_pose` is within tolerance of `reference`. O(1), no allocation.
  [[nodiscard]] bool reached(const core::ViewPose& true_pose, const core::ViewPose& reference) const;

 private:
  CaptureTolerance tolerance_;
  std::vector<Capture> captures_;
  std::unordered_set<std::uint32_t> done_;
};

}  // namespace saflip::sim
