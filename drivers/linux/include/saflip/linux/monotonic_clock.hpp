#pragma once
// hal::Clock on CLOCK_MONOTONIC: the firmware's clock (DESIGN 6). sleep_until_ns() is
// clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), so the executive's deadlines are absolute and
// the rate never drifts; a signal interrupting the sleep (EINTR) resumes it to the same deadline.
// (The executive's stop flag is looked at once the sleep returns: at most one period later.)
//
// No allocation, no exceptions; both calls are for the real-time thread.

#include <cstdint>

#include "saflip/hal/clock.hpp"

namespace saflip::drivers::linux {

class MonotonicClock final : public hal::Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() const override;
  void sleep_until_ns(std::int64_t t_ns) override;

  /// clock_nanosleep calls that returned EINTR and were resumed.
  [[nodiscard]] std::uint64_t interrupted_sleeps() const { return interrupted_; }

 private:
  std::uint64_t interrupted_ = 0;
};

}  // namespace saflip::drivers::linux
