#pragma once
// The simulator's hal::Clock (DESIGN 6, the SITL pattern): the shared Executive paces
// `saflip sim run` exactly as it paces the firmware, but here a sleep *advances simulated time*:
// sleep_until_ns(deadline) steps the vehicle's dynamics (200 Hz), the IMU and the links up to the
// deadline, casts the LiDAR over the steps since the last cycle (so its packets exist when the
// cycle reads them), and hands every step to the observer - which drains the flight software's
// rings into the records and the log on this same thread. No drainer thread, no wall clock: a run
// is deterministic.
//
// Order at a cycle's step, as the hand-written loop had it: step the world to the deadline, cast
// the LiDAR, (the executive runs the cycle), then - at the start of the next sleep - the observer
// drains the cycle's output and sees that step.
//
// The flight ends when the observer says so (mission DONE / ABORT) or at t_end_ns: the clock asks
// the executive to stop and stops moving the world (it jumps to the deadline it was asked for, so
// now_ns() >= deadline still holds, without simulating past the end).
//
// Host code, one thread: allocates its LiDAR track once at construction.

#include <cstdint>
#include <vector>

#include "saflip/hal/clock.hpp"
#include "saflip/rt/executive.hpp"
#include "saflip/sim/run/sim_rig.hpp"

namespace saflip::sim {

/// What sees the simulated flight step by step (the recorder).
class SimObserver {
 public:
  SimObserver() = default;
  SimObserver(const SimObserver&) = delete;
  SimObserver& operator=(const SimObserver&) = delete;
  SimObserver(SimObserver&&) = delete;
  SimObserver& operator=(SimObserver&&) = delete;
  virtual ~SimObserver() = default;
  /// After a flight-software cycle at t_ns: drain what it pushed.
  virtual void after_cycle(std::int64_t t_ns) = 0;
  /// After every dynamics step (at a cycle's step, after after_cycle). False ends the flight.
  virtual bool after_step(std::int64_t t_ns) = 0;
};

class SimClock final : public hal::Clock {
 public:
  SimClock(SimRig& rig, SimObserver& observer, std::int64_t t_end_ns);

  /// The executive to stop when the flight ends.
  void stop_with(rt::Executive& executive) { executive_ = &executive; }

  [[nodiscard]] std::int64_t now_ns() const override { return t_ns_; }
  void sleep_until_ns(std::int64_t t_ns) override;

  /// Lets the observer see the last cycle, if the executive returned right after one.
  void finish();
  [[nodiscard]] bool ended() const { return ended_; }

 private:
  void step();
  void settle_cycle();
  void end();

  SimRig& rig_;
  SimObserver& observer_;
  std::int64_t t_end_ns_;
  std::int64_t t_ns_ = kSimT0Ns;
  rt::Executive* executive_ = nullptr;
  bool cycle_pending_ = false;
  bool ended_ = false;
  std::vector<TimedViewPose> lidar_track_;  // true poses since the last cast
};

}  // namespace saflip::sim
