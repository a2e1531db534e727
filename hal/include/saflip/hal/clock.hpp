#pragma once
// Time source for the flight software. Times are int64 nanoseconds on CLOCK_MONOTONIC inside the
// firmware (DESIGN 3); the simulator supplies simulated time through the same interface.

#include <cstdint>

namespace saflip::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  /// Current time in ns. Must not allocate or block; callable from the real-time thread.
  [[nodiscard]] virtual std::int64_t now_ns() const = 0;
};

}  // namespace saflip::hal
