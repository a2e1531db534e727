#pragma once
// saflip-fw's MAVLink 2 link to PX4 or ArduPilot (DESIGN 5, 6; notes/mavlink.md), over any
// Transport (UDP or serial). One object is the firmware's pose source, reference sink, autopilot
// status, camera trigger and operator text channel.
//
// Per cycle the real-time thread calls:
//   poll(now_ns)             drains the transport, decodes, updates pose and autopilot status,
//                            answers TIMESYNC requests, queues events;
//   ... the app reads latest(), status(), calls send(), trigger(), send_text() ...
//   service(now_ns, health)  sends HEARTBEAT at 1 Hz (system_status from the caller's health: a
//                            loop that hangs stops calling service() and stops beating), the
//                            setpoint stream at its fixed rate (the newest reference, or the hold
//                            pose) and TIMESYNC requests;
//   pop_event(e)             hands out what happened (camera ACK / CAMERA_TRIGGER, pose resets,
//                            peer and mode changes) for the non-real-time side to log.
// None of these allocates, blocks or throws; each is O(bytes received) or O(1).
//
// Pose in: ODOMETRY (frame_id LOCAL_NED, child_frame_id BODY_FRD; what PX4 sends), or
// LOCAL_POSITION_NED + ATTITUDE_QUATERNION paired by the autopilot's time_boot_ms (what ArduPilot
// streams). NED/FRD become ENU/FLU once, here, with core/frames.hpp.
//
// Time: every estimate is stamped with its CLOCK_MONOTONIC *arrival* time (the kernel's receive
// timestamp for UDP). The autopilot's own clock (time_usec / time_boot_ms) is used only to pair
// LOCAL_POSITION_NED with ATTITUDE_QUATERNION and never mixed into t_ns. TIMESYNC is answered
// (PX4 and ArduPilot use it to map the companion's clock) and our own requests measure the
// offset and round trip, which counters() reports for the logs; it does not shift t_ns.
//
// Reset: an ODOMETRY reset_counter change, or a position jump beyond reset_jump_m from where the
// previous estimate and its velocity predict, increments PoseEstimate::reset_epoch and raises a
// kPoseReset event. The stored reference is then discarded (it was planned from the old
// estimate), references issued before the reset are refused, and the stream holds at the first
// estimate of the new epoch until a newer reference comes.
//
// Reference out: SET_POSITION_TARGET_LOCAL_NED, MAV_FRAME_LOCAL_NED, type_mask 0x09F8 (position
// and yaw), ENU yaw converted to NED yaw, streamed from the first service() call until the object
// goes away, so PX4 may switch into OFFBOARD (which needs a stream > 2 Hz) and stay there.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "saflip/hal/autopilot.hpp"
#include "saflip/hal/pose.hpp"
#include "saflip/hal/reference.hpp"
#include "saflip/mavlink/frame.hpp"
#include "saflip/mavlink_link/transport.hpp"

namespace saflip::drivers::mavlink_link {

struct MavlinkAutopilotConfig {
  std::uint8_t sysid = 1;  // ours; a companion shares its autopilot's system id
  std::uint8_t compid = mavlink::kMavCompIdOnboardComputer;
  std::uint8_t autopilot_sysid = 1;  // whose heartbeat and pose we follow; 0: the first autopilot heard
  std::uint8_t autopilot_compid = mavlink::kMavCompIdAutopilot1;
  std::uint8_t camera_compid = mavlink::kMavCompIdCamera;
  double setpoint_rate_hz = 20.0;
  double heartbeat_rate_hz = 1.0;
  double timesync_rate_hz = 1.0;                   // 0: never ask (requests from the autopilot are still answered)
  double reset_jump_m = 3.0;                       // a position this far from the prediction is a reset
  std::int64_t pair_window_ns = 30'000'000;        // LOCAL_POSITION_NED and ATTITUDE_QUATERNION at most this apart
  std::optional<mavlink::SigningKey> signing_key;  // verify signed frames with it (none: drop them)
};

/// What the companion tells the autopilot about itself (HEARTBEAT system_status, MAV_STATE).
enum class CompanionState : std::uint8_t {
  kBoot = 1,
  kStandby = 3,
  kActive = 4,
  kCritical = 5,
  kEmergency = 6,
};

/// The executive's health as the heartbeat reports it.
struct LinkHealth {
  CompanionState state = CompanionState::kActive;
};

enum class LinkEventKind : std::uint8_t {
  kPeerLearned,     // the transport locked onto the autopilot's address (ip, port)
  kAutopilotFound,  // first heartbeat of the autopilot (sysid, compid, autopilot_kind)
  kModeChanged,     // custom_mode or armed changed (custom_mode, armed, companion_mode)
  kCommandAck,      // COMMAND_ACK (command, result, sysid, compid)
  kCameraTrigger,   // CAMERA_TRIGGER (camera_seq, time_usec)
  kPoseReset,       // reset_epoch changed (reset_epoch, jump_m: 0 when by reset_counter)
  kTimesync,        // a TIMESYNC round trip completed (offset_ns, rtt_ns)
};
[[nodiscard]] const char* link_event_name(LinkEventKind k);

struct LinkEvent {
  LinkEventKind kind = LinkEventKind::kPeerLearned;
  std::int64_t t_ns = 0;  // CLOCK_MONOTONIC
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  hal::AutopilotKind autopilot_kind = hal::AutopilotKind::kUnknown;
  std::uint32_t ip = 0;  // host order
  std::uint16_t port = 0;
  std::uint32_t custom_mode = 0;
  bool armed = false;
  bool companion_mode = false;
  std::uint16_t command = 0;
  std::uint8_t result = 0;  // MAV_RESULT
  std::uint32_t camera_seq = 0;
  std::uint64_t time_usec = 0;  // autopilot clock, as sent
  std::uint32_t reset_epoch = 0;
  double jump_m = 0.0;
  std::int64_t offset_ns = 0;
  std::int64_t rtt_ns = 0;
};

struct LinkCounters {
  mavlink::ParserCounters parser{};
  TransportCounters transport{};
  std::uint64_t frames_sent = 0;
  std::uint64_t send_failed = 0;  // transport refused (includes no peer yet)
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t setpoints_sent = 0;
  std::uint64_t setpoints_no_pose = 0;  // stream slots with neither a reference nor a pose to hold
  std::uint64_t captures_sent = 0;
  std::uint64_t texts_sent = 0;
  std::uint64_t timesync_answered = 0;
  std::uint64_t timesync_requests = 0;
  std::int64_t timesync_offset_ns = 0;  // autopilot clock - ours, from the newest round trip
  std::int64_t timesync_rtt_ns = 0;
  std::uint64_t from_other_systems = 0;  // frames of other (sysid, compid) than the autopilot's, ignored
  std::uint64_t poses = 0;               // estimates accepted
  std::uint64_t pose_wrong_frame = 0;    // ODOMETRY not LOCAL_NED / BODY_FRD
  std::uint64_t pose_invalid = 0;        // non-finite values, a zero quaternion, or quality -1
  std::uint64_t pose_unpaired = 0;  // LOCAL_POSITION_NED / ATTITUDE_QUATERNION replaced unused (no partner in time)
  std::uint64_t pose_resets = 0;
  std::uint64_t references_refused = 0;  // issued before the newest pose reset
  std::uint64_t references_invalid = 0;  // non-finite position or yaw, refused
  std::uint64_t events_overflow = 0;     // events lost because nobody popped them
};

class MavlinkAutopilot final : public hal::PoseSource,
                               public hal::ReferenceSink,
                               public hal::AutopilotLink,
                               public hal::CameraTrigger,
                               public hal::OperatorText {
 public:
  static constexpr std::size_t kEventCapacity = 64;

  /// `transport` must outlive this object. No allocation.
  MavlinkAutopilot(const MavlinkAutopilotConfig& cfg, Transport& transport);

  /// Drains the transport and handles every frame. Returns the number of frames accepted.
  int poll(std::int64_t now_ns);
  /// Sends what is due at now_ns: heartbeat, setpoint, timesync request.
  void service(std::int64_t now_ns, const LinkHealth& health);
  /// Takes the oldest event; false when there is none.
  bool pop_event(LinkEvent& out);
  [[nodiscard]] const LinkCounters& counters() const;

  // hal::PoseSource
  bool latest(hal::PoseEstimate& out) override;
  // hal::ReferenceSink: stores the reference; service() streams it. False when refused (issued
  // before the newest pose reset).
  bool send(const hal::Reference& ref) override;
  // hal::AutopilotLink
  [[nodiscard]] hal::AutopilotStatus status() const override { return status_; }
  // hal::CameraTrigger: MAV_CMD_IMAGE_START_CAPTURE (one image, param4 = sequence) in
  // COMMAND_LONG to the camera component, sent at once.
  bool trigger(const hal::CaptureRequest& request) override;
  // hal::OperatorText: STATUSTEXT, severity passed through, text cut to 50 characters.
  bool send_text(hal::TextSeverity severity, std::string_view text) override;

  /// The setpoint the stream sends now, in map (ENU): the newest reference or the hold pose;
  /// false when there is neither yet.
  [[nodiscard]] bool current_setpoint(core::ViewPose& out) const;

 private:
  template <typename M>
  bool send_message(const M& m);
  void handle(const mavlink::Frame& f, const RxChunk& chunk);
  void on_heartbeat(const mavlink::Frame& f, const RxChunk& chunk);
  void on_odometry(const mavlink::Frame& f, std::int64_t t_ns);
  void on_local_position(const mavlink::Frame& f, std::int64_t t_ns);
  void on_attitude(const mavlink::Frame& f, std::int64_t t_ns);
  void on_timesync(const mavlink::Frame& f, std::int64_t t_ns);
  void on_command_ack(const mavlink::Frame& f, std::int64_t t_ns);
  void on_camera_trigger(const mavlink::Frame& f, std::int64_t t_ns);
  void try_pair(std::int64_t t_ns);
  void publish_pose(hal::PoseEstimate e, bool reset_by_counter);
  void push_event(const LinkEvent& e);
  void send_setpoint(std::int64_t now_ns);
  [[nodiscard]] bool from_autopilot(const mavlink::Frame& f) const;

  MavlinkAutopilotConfig cfg_;
  Transport& transport_;
  mavlink::Parser parser_;
  mavlink::FrameWriter writer_;
  mavlink::Frame frame_{};
  mavlink::FrameBuffer tx_{};
  mutable LinkCounters counters_{};

  hal::AutopilotStatus status_{};
  std::uint8_t autopilot_sysid_ = 0;  // 0 until known
  std::uint8_t autopilot_compid_ = 0;

  hal::PoseEstimate pose_{};
  bool have_pose_ = false;
  bool have_reset_counter_ = false;
  std::uint8_t last_reset_counter_ = 0;
  std::int64_t reset_t_ns_ = -1;  // arrival time of the newest reset
  // ArduPilot's pair
  mavlink::LocalPositionNed lpn_{};
  bool have_lpn_ = false;
  bool lpn_used_ = false;  // in a published estimate
  mavlink::AttitudeQuaternion att_{};
  bool have_att_ = false;
  bool att_used_ = false;

  hal::Reference reference_{};
  bool have_reference_ = false;
  core::ViewPose hold_{};
  bool have_hold_ = false;

  bool started_ = false;
  std::int64_t t_start_ns_ = 0;
  std::int64_t next_heartbeat_ns_ = 0;
  std::int64_t next_setpoint_ns_ = 0;
  std::int64_t next_timesync_ns_ = 0;
  std::int64_t setpoint_period_ns_ = 0;
  std::int64_t heartbeat_period_ns_ = 0;
  std::int64_t timesync_period_ns_ = 0;
  std::int64_t last_timesync_sent_ns_ = 0;
  std::int64_t last_now_ns_ = 0;
  std::uint64_t last_signing_ts_ = 0;

  std::array<LinkEvent, kEventCapacity> events_{};
  std::size_t event_head_ = 0;
  std::size_t event_count_ = 0;
};

}  // namespace saflip::drivers::mavlink_link
