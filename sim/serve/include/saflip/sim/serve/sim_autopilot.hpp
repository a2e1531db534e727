#pragma once
// The simulated autopilot of `saflip sim serve` (DESIGN 7, notes/mavlink.md): it flies the
// simulator's multirotor and speaks MAVLink 2 with drivers/mavlink's codec, behaving at the link
// as PX4 or ArduCopter does toward an onboard companion, plus the camera component.
//
//   out: HEARTBEAT at 1 Hz (type quadrotor; PX4: autopilot 12, custom_mode main << 16 | sub << 24,
//        base_mode 157 armed; ArduPilot: autopilot 3, custom_mode = copter mode, base_mode 217),
//        sent at once on a mode change; the pose estimate at 50 Hz: PX4 ODOMETRY (LOCAL_NED /
//        BODY_FRD, velocity in body FRD, covariances unknown, quality 100), ArduPilot
//        LOCAL_POSITION_NED + ATTITUDE_QUATERNION with one time_boot_ms; TIMESYNC answers.
//   in:  SET_POSITION_TARGET_LOCAL_NED (LOCAL_NED, position bits clear; yaw unless masked): the
//        vehicle tracks the newest one while the companion is in control; COMMAND_LONG
//        MAV_CMD_IMAGE_START_CAPTURE to the camera (component 100 or 0): COMMAND_ACK (ACCEPTED)
//        and CAMERA_TRIGGER (seq = param4) from the camera component; STATUSTEXT and HEARTBEAT
//        of the companion are reported to the owner.
//
// Modes. It starts armed and hovering at the mission's start in PX4 POSCTL / ArduCopter LOITER,
// as after the operator's take-off. The operator's hand-over is simulated: once the companion's
// setpoint stream has run for more than engage_after_s without a gap (PX4 refuses OFFBOARD
// without a stream), it switches to OFFBOARD / GUIDED, once. PX4 in OFFBOARD with no setpoint
// for offboard_loss_s (COM_OF_LOSS_T) holds position (AUTO_LOITER, COM_OBL_RC_ACT = hold);
// ArduCopter keeps its last position target (position targets do not time out in GUIDED).
// take_control_back() is the operator switching to POSCTL / LOITER (after DONE, or a fault).
//
// Host code, one thread: handle() and tick() do not allocate (the owner's callbacks may).

#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "saflip/mavlink/frame.hpp"
#include "saflip/sim/vehicle/multirotor.hpp"

namespace saflip::sim {

enum class AutopilotKind : std::uint8_t { kPx4, kArduPilot };

struct SimAutopilotConfig {
  AutopilotKind kind = AutopilotKind::kPx4;
  std::uint8_t sysid = 1;
  std::uint8_t compid = 1;
  std::uint8_t camera_compid = 100;
  double engage_after_s = 1.0;   // the operator switches to OFFBOARD / GUIDED after this much stream
  double stream_gap_s = 0.5;     // a longer gap between setpoints breaks the stream (PX4: > 2 Hz)
  double offboard_loss_s = 1.0;  // PX4 COM_OF_LOSS_T
  double pose_rate_hz = 50.0;
  double heartbeat_rate_hz = 1.0;
  bool auto_engage = true;  // false: stays in POSCTL / LOITER until engage() is called
};

struct SimAutopilotCounters {
  std::uint64_t frames = 0;            // accepted from the companion's system
  std::uint64_t foreign_frames = 0;    // from another system id: ignored
  std::uint64_t unhandled_frames = 0;  // valid frames of messages an autopilot ignores here
  std::uint64_t setpoints = 0;
  std::uint64_t setpoints_ignored = 0;  // wrong frame, position masked, another target, not finite
  std::uint64_t camera_commands = 0;
  std::uint64_t camera_triggers = 0;  // CAMERA_TRIGGER sent
  std::uint64_t commands_unsupported = 0;
  std::uint64_t texts = 0;
  std::uint64_t timesync_answers = 0;
  std::uint64_t companion_heartbeats = 0;
  std::uint64_t mode_changes = 0;
  std::uint64_t offboard_losses = 0;
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t poses_sent = 0;
};

/// What the autopilot tells its owner.
struct SimAutopilotEvents {
  std::function<void(std::span<const std::uint8_t>)> send;  // a frame to the companion
  std::function<void(std::int64_t t_ns, std::uint8_t severity, const std::string& text)> text;
  std::function<void(std::int64_t t_ns, std::uint32_t seq)> capture;  // an image taken now
  std::function<void(std::int64_t t_ns, const std::string& mode)> mode;
};

class SimAutopilot {
 public:
  /// The vehicle must outlive this object; its current reference is the hover pose.
  SimAutopilot(const SimAutopilotConfig& cfg, Multirotor& vehicle, SimAutopilotEvents events);

  /// A frame from the link (already checked by the parser).
  void handle(const drivers::mavlink::Frame& f, std::int64_t t_ns);
  /// Mode rules, heartbeat and pose stream at t_ns; call after every dynamics step.
  void tick(std::int64_t t_ns);

  /// The operator switches to OFFBOARD / GUIDED (PX4 refuses without a stream in the last
  /// second: false). Disarmed vehicles are never switched.
  bool engage(std::int64_t t_ns);
  /// The operator takes control back: POSCTL / LOITER, holding where the vehicle is.
  void take_control_back(std::int64_t t_ns);
  /// Heartbeats stop / start (a link fault).
  void set_heartbeat(bool on) { heartbeat_on_ = on; }

  [[nodiscard]] bool companion_in_control() const;
  [[nodiscard]] const char* mode_name() const;
  [[nodiscard]] std::uint32_t custom_mode() const;
  [[nodiscard]] std::int64_t last_companion_heartbeat_ns() const { return last_companion_hb_ns_; }
  [[nodiscard]] const SimAutopilotCounters& counters() const { return counters_; }

 private:
  enum class Mode : std::uint8_t { kManualHold, kCompanion, kAutoHold };
  void set_mode(Mode m, std::int64_t t_ns);
  void hold_here();
  void send_heartbeat(std::int64_t t_ns);
  void send_pose(std::int64_t t_ns);
  void on_setpoint(const drivers::mavlink::Frame& f, std::int64_t t_ns);
  void on_command(const drivers::mavlink::Frame& f, std::int64_t t_ns);
  template <typename M>
  void emit(drivers::mavlink::FrameWriter& w, const M& m);

  SimAutopilotConfig cfg_;
  Multirotor& vehicle_;
  SimAutopilotEvents events_;
  drivers::mavlink::FrameWriter autopilot_writer_;
  drivers::mavlink::FrameWriter camera_writer_;
  drivers::mavlink::FrameBuffer buf_{};
  Mode mode_ = Mode::kManualHold;
  bool armed_ = true;
  bool engaged_once_ = false;
  bool heartbeat_on_ = true;
  bool have_setpoint_ = false;
  std::int64_t stream_start_ns_ = 0;
  std::int64_t last_setpoint_ns_ = 0;
  std::int64_t last_companion_hb_ns_ = -1;
  std::int64_t next_heartbeat_ns_ = 0;
  std::int64_t next_pose_ns_ = 0;
  std::int64_t t0_ns_ = -1;
  SimAutopilotCounters counters_{};
};

}  // namespace saflip::sim
