#pragma once
// The per-cycle duties of an autopilot driver that hal's interfaces do not cover (DESIGN 6,
// notes/mavlink.md): take in what arrived, send what is due (heartbeat, setpoint stream), and hand
// the camera's feedback to the application. The MAVLink driver is adapted to this in saflip-fw;
// tests and the simulator implement it directly.
//
// Threading: every call from the real-time thread; implementations must not block or allocate.

#include <cstdint>

namespace saflip::rt {

/// MAV_STATE values the companion reports in its heartbeat.
enum class CompanionState : std::uint8_t {
  kStandby = 3,   // waiting: no control from the autopilot, or mission not started / finished
  kActive = 4,    // flying the mission
  kCritical = 5,  // holding for a failure (stale sensor, lost link, safety veto)
};

/// What the camera said about an image request. MAVLink carries no request number in either, so
/// they are matched to requests in order (the oldest request still without one).
struct CameraEvent {
  enum class Kind : std::uint8_t { kAck, kTrigger };
  Kind kind = Kind::kAck;
  std::int64_t t_ns = 0;         // CLOCK_MONOTONIC arrival time
  std::uint8_t result = 0;       // kAck: MAV_RESULT (0 accepted)
  std::uint32_t camera_seq = 0;  // kTrigger: CAMERA_TRIGGER.seq (the camera's own count)
};

class AutopilotDriver {
 public:
  AutopilotDriver() = default;
  AutopilotDriver(const AutopilotDriver&) = delete;
  AutopilotDriver& operator=(const AutopilotDriver&) = delete;
  AutopilotDriver(AutopilotDriver&&) = delete;
  AutopilotDriver& operator=(AutopilotDriver&&) = delete;
  virtual ~AutopilotDriver() = default;
  /// Drains the link: pose, status and camera feedback become readable. O(frames arrived).
  virtual void poll(std::int64_t now_ns) = 0;
  /// Sends what is due at now_ns: the heartbeat (carrying `state`) and the setpoint stream.
  virtual void service(std::int64_t now_ns, CompanionState state) = 0;
  /// Oldest camera feedback not yet taken; false when there is none. O(1).
  virtual bool pop_camera_event(CameraEvent& out) = 0;
};

}  // namespace saflip::rt
