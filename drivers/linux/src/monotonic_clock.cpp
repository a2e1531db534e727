#include "saflip/linux/monotonic_clock.hpp"

#include <cerrno>
#include <ctime>

#include "saflip/linux/time.hpp"

namespace saflip::drivers::linux {

std::int64_t MonotonicClock::now_ns() const {
  return monotonic_ns();
}

void MonotonicClock::sleep_until_ns(std::int64_t t_ns) {
  const timespec deadline = to_timespec(t_ns);
  while (true) {
    // clock_nanosleep returns the error number rather than setting errno.
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr);
    if (rc != EINTR) {
      return;  // 0, or EINVAL for a deadline the kernel refuses (negative): nothing to wait for
    }
    ++interrupted_;
  }
}

}  // namespace saflip::drivers::linux
