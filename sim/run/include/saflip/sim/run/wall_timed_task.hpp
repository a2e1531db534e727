#pragma once
// Wraps the executive's task and times each cycle on the host's wall clock. In the simulator the
// executive's own cycle-time histogram reads simulated time, in which a cycle takes no time; the
// planner-latency metric (DESIGN 7.1) wants the real computation time.
//
// Host code (steady_clock), one thread, no allocation.

#include <chrono>
#include <cstdint>

#include "saflip/rt/cycle_task.hpp"

namespace saflip::sim {

class WallTimedTask final : public rt::CycleTask {
 public:
  explicit WallTimedTask(rt::CycleTask& inner) : inner_(inner) {}
  void run_cycle(std::int64_t now_ns) override {
    const auto t0 = std::chrono::steady_clock::now();
    inner_.run_cycle(now_ns);
    last_us_ = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  }
  /// Wall-clock duration of the last run_cycle, in microseconds.
  [[nodiscard]] double last_us() const { return last_us_; }

 private:
  rt::CycleTask& inner_;
  double last_us_ = 0.0;
};

}  // namespace saflip::sim
