#pragma once
// Time on Linux as the firmware counts it: int64 nanoseconds on CLOCK_MONOTONIC (DESIGN 3).
//
// Kernel receive timestamps (SO_TIMESTAMPNS on UDP and CAN sockets) are CLOCK_REALTIME, which NTP
// or an operator may step; the drivers map each batch onto CLOCK_MONOTONIC with the offset
// between the two clocks measured at the time of the batch (realtime_minus_monotonic_ns), so a
// step of the wall clock shifts at most the batch it falls into.
//
// All functions: no allocation, no exceptions, callable from the real-time thread.

#include <cstdint>
#include <ctime>

namespace saflip::drivers::linux {

inline constexpr std::int64_t kNsPerSecond = 1'000'000'000;

/// timespec -> ns (tv_nsec in [0, 1e9) as the kernel gives it).
[[nodiscard]] constexpr std::int64_t to_ns(const timespec& ts) {
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerSecond + ts.tv_nsec;
}
/// ns -> timespec with tv_nsec in [0, 1e9), negative times included (floor division).
[[nodiscard]] constexpr timespec to_timespec(std::int64_t ns) {
  std::int64_t sec = ns / kNsPerSecond;
  std::int64_t rem = ns % kNsPerSecond;
  if (rem < 0) {
    rem += kNsPerSecond;
    --sec;
  }
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(sec);
  ts.tv_nsec = static_cast<long>(rem);
  return ts;
}

/// clock_gettime(id) in ns; -1 when the clock does not exist.
[[nodiscard]] std::int64_t clock_ns(clockid_t id);
/// CLOCK_MONOTONIC now, in ns.
[[nodiscard]] std::int64_t monotonic_ns();

/// CLOCK_REALTIME minus CLOCK_MONOTONIC now, read with the monotonic clock on both sides of the
/// realtime read so the two samples are at most one clock read apart.
[[nodiscard]] std::int64_t realtime_minus_monotonic_ns();

/// A kernel receive timestamp (CLOCK_REALTIME) on CLOCK_MONOTONIC, given the offset above.
[[nodiscard]] constexpr std::int64_t kernel_stamp_to_monotonic_ns(const timespec& realtime_stamp,
                                                                  std::int64_t realtime_minus_monotonic) {
  return to_ns(realtime_stamp) - realtime_minus_monotonic;
}

}  // namespace saflip::drivers::linux
