#include "saflip/linux/time.hpp"

namespace saflip::drivers::linux {

std::int64_t clock_ns(clockid_t id) {
  timespec ts{};
  if (clock_gettime(id, &ts) != 0) {
    return -1;
  }
  return to_ns(ts);
}

std::int64_t monotonic_ns() {
  return clock_ns(CLOCK_MONOTONIC);
}

std::int64_t realtime_minus_monotonic_ns() {
  const std::int64_t mono0 = monotonic_ns();
  const std::int64_t real = clock_ns(CLOCK_REALTIME);
  const std::int64_t mono1 = monotonic_ns();
  return real - (mono0 + (mono1 - mono0) / 2);
}

}  // namespace saflip::drivers::linux
