#pragma once
// The fixed-rate executive (DESIGN 6): one loop, on the calling thread, that runs a CycleTask once
// per period over hal::Clock. The firmware gives it the MonotonicClock (drivers/linux), so a sleep
// is clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME); `saflip sim run` gives it a simulated clock
// whose sleep advances the simulated world, so the simulator runs this very loop.
//
// Pacing: absolute deadlines t0 + k * period, never "now + period", so the rate does not drift
// with the cycle's own duration. Overruns: a cycle that ends after the next deadline (which covers
// a wake-up later than one period past its deadline) is counted, and the deadlines it missed are
// skipped - the next cycle waits for the first deadline still ahead, as ros2_control's
// `overruns.manage` and ArduPilot's "lost sync" do - so a stall never turns into a burst of
// back-to-back cycles.
//
// Measured every cycle: wake-up latency (clock time on waking minus the deadline, cyclictest's
// figure) and cycle time (the task's run_cycle), into preallocated histograms; summarised in
// health() about once a second and at the end of run().
//
// Threading: run() and health() on the loop thread (the task may read health() inside
// run_cycle); request_stop() from any thread or a signal handler. No allocation after
// construction, no exceptions.

#include <atomic>
#include <cstdint>
#include <string>

#include "saflip/hal/clock.hpp"
#include "saflip/rt/cycle_task.hpp"
#include "saflip/rt/latency_histogram.hpp"

namespace saflip::rt {

struct ExecutiveConfig {
  double rate_hz = 50.0;            // > 0 and at most 100 kHz
  std::uint64_t max_cycles = 0;     // stop after this many cycles; 0: until request_stop()
  std::uint32_t summary_every = 0;  // refresh health()'s percentiles every N cycles; 0: about 1 s
};

/// What a task (and, copied into a ring, the non-real-time side) sees of the loop. Fixed-size.
struct ExecutiveHealth {
  std::int64_t period_ns = 0;
  std::uint64_t cycles = 0;           // run_cycle calls so far
  std::uint64_t overruns = 0;         // cycles that ended after the next deadline
  std::uint64_t late_wakeups = 0;     // of which woke more than one period after their deadline
  std::uint64_t skipped_periods = 0;  // deadlines dropped by the skip policy
  std::int64_t last_wake_ns = 0;      // clock time when the last cycle began
  std::int64_t last_wake_latency_ns = 0;
  std::int64_t last_cycle_ns = 0;
  LatencySummary wake_latency{};  // refreshed every summary_every cycles and at the end
  LatencySummary cycle_time{};
};

/// A one-line, human-readable summary for the log or stderr at exit. Allocates.
std::string to_text(const ExecutiveHealth& h);

/// Why run() returned.
enum class RunEnd : std::uint8_t {
  kStopRequested,  // request_stop() (a signal, the task, another thread)
  kMaxCycles,      // cfg.max_cycles reached
  kBadConfig,      // rate_hz out of range: nothing ran
};
const char* to_string(RunEnd e);

class Executive {
 public:
  /// Keeps a reference to `clock`, which must outlive the executive.
  explicit Executive(hal::Clock& clock, const ExecutiveConfig& cfg = {});

  /// Null when cfg is usable, else what is wrong with it (a static string).
  [[nodiscard]] static const char* check(const ExecutiveConfig& cfg);

  /// Runs `task` every period until stopped; the first deadline is one period after the clock's
  /// time on entry. A stop requested before run() makes it return at once (no cycle). Blocks the
  /// calling thread; allocates nothing.
  RunEnd run(CycleTask& task);

  /// Async-signal-safe (one lock-free atomic store): a SIGTERM handler may call it. The loop
  /// returns before its next cycle; with a sleeping clock, within one period.
  void request_stop() noexcept { stop_.store(true, std::memory_order_relaxed); }
  [[nodiscard]] bool stop_requested() const noexcept { return stop_.load(std::memory_order_relaxed); }

  [[nodiscard]] const ExecutiveHealth& health() const { return health_; }
  [[nodiscard]] const LatencyHistogram& wake_latency() const { return wake_latency_; }
  [[nodiscard]] const LatencyHistogram& cycle_time() const { return cycle_time_; }
  [[nodiscard]] std::int64_t period_ns() const { return period_ns_; }

 private:
  void refresh_summary();

  static_assert(std::atomic<bool>::is_always_lock_free, "request_stop() must be async-signal-safe");

  hal::Clock& clock_;
  ExecutiveConfig cfg_;
  std::int64_t period_ns_ = 0;
  std::uint32_t summary_every_ = 1;
  std::atomic<bool> stop_{false};
  ExecutiveHealth health_{};
  LatencyHistogram wake_latency_{};
  LatencyHistogram cycle_time_{};
};

}  // namespace saflip::rt
