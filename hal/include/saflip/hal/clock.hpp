#pragma once
// Time source for the flight software. Times are int64 nanoseconds on CLOCK_MONOTONIC inside the
// firmware (DESIGN 3); the simulator supplies simulated time through the same interface, so the
// executive that paces the firmware's loop paces the simulator's too (DESIGN 6).

#include <cstdint>

namespace saflip::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  /// Current time in ns. Must not allocate or block; callable from the real-time thread.
  [[nodiscard]] virtual std::int64_t now_ns() const = 0;
  /// Returns once now_ns() >= t_ns (at once when it already is). The firmware's clock sleeps
  /// (clock_nanosleep on an absolute CLOCK_MONOTONIC deadline); the simulator's advances simulated
  /// time to t_ns, running the simulated world up to it. Called by the executive between cycles,
  /// on the real-time thread; must not allocate.
  virtual void sleep_until_ns(std::int64_t t_ns) = 0;
};

}  // namespace saflip::hal
