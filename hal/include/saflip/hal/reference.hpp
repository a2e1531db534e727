#pragma once
// Reference sink interface (DESIGN 4, 5): where the flight software sends the view pose the
// autopilot should fly to. Roll and pitch references are zero (DESIGN 4.1).

#include <cstdint>

#include "saflip/core/pose.hpp"

namespace saflip::hal {

struct Reference {
  std::int64_t t_ns = 0;  // when it was issued
  core::ViewPose pose{};  // position in map and yaw
  bool hold = false;      // hover here (HOLD, DONE, ABORT): the autopilot should brake
};

class ReferenceSink {
 public:
  virtual ~ReferenceSink() = default;
  /// Hands the reference over. Returns false when it could not be sent (counted by the sink).
  /// Non-blocking, no allocation; real-time thread.
  virtual bool send(const Reference& ref) = 0;
};

}  // namespace saflip::hal
