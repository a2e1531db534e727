#pragma once
// Mission events (DESIGN 4.4): every state change, and every landmark and sweep change inside a
// state, with its reason and time, into a fixed-capacity buffer the telemetry side drains.
// No allocation after construction; a full buffer drops new events and counts them.

#include <array>
#include <cstdint>
#include <span>

#include "saflip/core/safety.hpp"

namespace saflip::core {

enum class MissionState : std::uint8_t { kIdle, kTransit, kInspect, kHold, kReturn, kDone, kAbort };
[[nodiscard]] const char* to_string(MissionState s);

enum class EventReason : std::uint8_t {
  kStarted,               // IDLE -> TRANSIT: operator started the mission
  kFirstLandmarkReached,  // TRANSIT -> INSPECT: W_1 reached
  kLandmarkReached,       // INSPECT: W_j reached, now toward W_j+1 (landmark = j+1)
  kVerticalSwitch,        // horizontal sweep done: vertical overlap switch begins
  kHorizontalSweep,       // a horizontal sweep begins (after a vertical switch or at the start)
  kAllLandmarksReached,   // INSPECT -> RETURN
  kReturnApproach,        // RETURN: tangentially at the start, direct approach begins
  kReturnComplete,        // RETURN -> DONE
  kNoSurface,             // -> HOLD: no point of the surface of interest
  kSafetyVeto,            // -> HOLD: safety refused the horizon (veto says why)
  kStaleSensor,           // -> HOLD: a sensor is older than its limit (stale says which)
  kResumed,               // HOLD -> the state it interrupted
  kHoldTimeout,           // HOLD -> RETURN after hold_timeout
  kNoSurfaceReturn,       // HOLD -> RETURN (on_no_surface: return)
  kReturnBlocked,         // HOLD (interrupting RETURN) timed out -> ABORT
  kOperatorAbort,         // -> ABORT
  kNonFiniteInput,        // -> HOLD: the pose estimate is not finite (refused, counted; hold at the last finite pose)
  kCommandedReturn,       // -> RETURN: the flight software's own failsafe (autopilot link lost)
};
[[nodiscard]] const char* to_string(EventReason r);

struct MissionEvent {
  MissionState state = MissionState::kIdle;  // state after the event
  EventReason reason = EventReason::kStarted;
  std::int64_t t_ns = 0;
  std::uint32_t landmark = 0;  // index of the current target landmark (0-based)
  VetoReason veto = VetoReason::kNone;
  StaleSensor stale = StaleSensor::kNone;
};

class EventBuffer {
 public:
  static constexpr std::uint32_t kCapacity = 256;

  /// O(1), no allocation. Returns false (and counts the drop) when full.
  bool push(const MissionEvent& e) {
    if (size_ >= kCapacity) {
      ++dropped_;
      return false;
    }
    events_[size_++] = e;
    return true;
  }
  [[nodiscard]] std::span<const MissionEvent> events() const { return {events_.data(), size_}; }
  /// The consumer calls this after copying the events out.
  void clear() { size_ = 0; }
  [[nodiscard]] std::uint32_t size() const { return size_; }
  [[nodiscard]] std::uint64_t dropped() const { return dropped_; }

 private:
  std::array<MissionEvent, kCapacity> events_{};
  std::uint32_t size_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace saflip::core
