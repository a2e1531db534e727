#pragma once
// The autopilot as the flight software sees it (DESIGN 5, 6; notes/mavlink.md): who flies, whether
// it has handed control to the companion, the camera it triggers and the operator's text channel.
// A MAVLink driver implements these over UDP or serial; the simulator implements them in process.
// Pose in and reference out are hal::PoseSource and hal::ReferenceSink (pose.hpp, reference.hpp).
//
// Threading: every call below is made from the real-time thread; implementations must not block
// or allocate, and are O(1) unless stated.

#include <cstdint>
#include <string_view>

#include "saflip/core/pose.hpp"

namespace saflip::hal {

enum class AutopilotKind : std::uint8_t { kUnknown, kPx4, kArduPilot, kOther };

/// What the newest autopilot heartbeat said, and when it came.
struct AutopilotStatus {
  bool heard = false;                    // a heartbeat from the autopilot has arrived
  std::int64_t last_heartbeat_t_ns = 0;  // CLOCK_MONOTONIC arrival time of the newest one
  AutopilotKind kind = AutopilotKind::kUnknown;
  bool armed = false;              // base_mode bit 128 (MAV_MODE_FLAG_SAFETY_ARMED)
  bool companion_mode = false;     // PX4 OFFBOARD or ArduPilot GUIDED: the companion may steer
  std::uint32_t custom_mode = 0;   // as sent, for logs
  std::uint8_t system_status = 0;  // MAV_STATE, for logs
};

class AutopilotLink {
 public:
  virtual ~AutopilotLink() = default;
  /// The newest status. The caller decides staleness from last_heartbeat_t_ns.
  [[nodiscard]] virtual AutopilotStatus status() const = 0;
};

/// One image requested at a view pose the vehicle reached (DESIGN 7.1).
struct CaptureRequest {
  std::uint32_t sequence = 0;  // 1-based, one per request; MAV_CMD_IMAGE_START_CAPTURE param4
  std::int64_t t_ns = 0;
  core::ViewPose pose{};       // where the estimate says the vehicle is, map
  std::uint32_t landmark = 0;  // target landmark when it was taken (0-based)
  std::int32_t sweep = -1;     // horizontal sweep it belongs to; -1 transit or vertical switch
};

class CameraTrigger {
 public:
  virtual ~CameraTrigger() = default;
  /// Asks the camera for one image. False when it could not be sent (counted by the sender).
  virtual bool trigger(const CaptureRequest& request) = 0;
};

/// MAV_SEVERITY's values, so a MAVLink sender can pass them through.
enum class TextSeverity : std::uint8_t {
  kEmergency = 0,
  kAlert = 1,
  kCritical = 2,
  kError = 3,
  kWarning = 4,
  kNotice = 5,
  kInfo = 6,
  kDebug = 7,
};

class OperatorText {
 public:
  virtual ~OperatorText() = default;
  /// Sends a short text to the operator's ground station (at most 50 characters are carried;
  /// longer text is cut). Rate limiting is the caller's. False when it could not be sent.
  virtual bool send_text(TextSeverity severity, std::string_view text) = 0;
};

}  // namespace saflip::hal
