#pragma once
// What the executive runs once per period: the firmware's flight application, or in the simulator
// the same application over simulated devices (DESIGN 6, "one executive, two wirings").

#include <cstdint>

namespace saflip::rt {

class CycleTask {
 public:
  CycleTask() = default;
  CycleTask(const CycleTask&) = delete;
  CycleTask& operator=(const CycleTask&) = delete;
  CycleTask(CycleTask&&) = delete;
  CycleTask& operator=(CycleTask&&) = delete;
  virtual ~CycleTask() = default;

  /// One cycle. now_ns is the clock's time on waking (CLOCK_MONOTONIC in the firmware, simulated
  /// time in the simulator), at or after the period's deadline. Called on the real-time thread:
  /// must not allocate, block or throw, and should return well within one period.
  virtual void run_cycle(std::int64_t now_ns) = 0;
};

}  // namespace saflip::rt
