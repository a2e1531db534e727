#pragma once
// The MAVLink 2 messages saflip speaks (common.xml / minimal.xml; notes/mavlink.md), with their
// payload layouts: fields sorted by type size (largest first, stable), extensions last in
// declaration order. Field names are the XML's; units and frames are MAVLink's (NED / FRD, ms or
// us of the autopilot's clock): the autopilot driver converts them, once, at the boundary.
//
// encode_payload() writes the whole payload (kMaxBytes) and returns kMaxBytes; the frame writer
// strips trailing zeros. decode_payload() reads a zero-filled payload of at least kMaxBytes (the
// parser zero-fills short ones) and cannot fail. message_info() describes every id the codec
// knows. All: pure, no allocation, O(payload), any thread.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace saflip::drivers::mavlink {

/// What the codec knows of one message id.
struct MessageInfo {
  std::uint32_t id = 0;
  std::uint8_t crc_extra = 0;
  std::uint8_t min_bytes = 0;  // payload without extensions
  std::uint8_t max_bytes = 0;  // with extensions
  const char* name = "";       // as in the XML, e.g. "HEARTBEAT"
};

/// The codec's entry for `msgid`, or nullptr when it does not know it. O(number of messages).
[[nodiscard]] const MessageInfo* message_info(std::uint32_t msgid);
/// Every message the codec knows, in id order.
[[nodiscard]] std::span<const MessageInfo> known_messages();

// Enumerations used by saflip (values from common.xml / minimal.xml).
inline constexpr std::uint8_t kMavTypeQuadrotor = 2;
inline constexpr std::uint8_t kMavTypeOnboardController = 18;
inline constexpr std::uint8_t kMavAutopilotArduPilotMega = 3;
inline constexpr std::uint8_t kMavAutopilotInvalid = 8;
inline constexpr std::uint8_t kMavAutopilotPx4 = 12;
inline constexpr std::uint8_t kMavModeFlagSafetyArmed = 128;
inline constexpr std::uint8_t kMavModeFlagCustomModeEnabled = 1;
inline constexpr std::uint8_t kMavFrameLocalNed = 1;
inline constexpr std::uint8_t kMavFrameBodyFrd = 12;
inline constexpr std::uint16_t kMavCmdImageStartCapture = 2000;
inline constexpr std::uint8_t kMavCompIdAutopilot1 = 1;
inline constexpr std::uint8_t kMavCompIdCamera = 100;
inline constexpr std::uint8_t kMavCompIdOnboardComputer = 191;
/// POSITION_TARGET_TYPEMASK with only position and yaw used (bits set = ignored).
inline constexpr std::uint16_t kTypeMaskPositionYaw = 0x09F8;
inline constexpr std::uint8_t kMavlinkVersion = 3;

/// HEARTBEAT (0).
struct Heartbeat {
  static constexpr std::uint32_t kId = 0;
  static constexpr std::uint8_t kCrcExtra = 50;
  static constexpr std::uint8_t kMinBytes = 9;
  static constexpr std::uint8_t kMaxBytes = 9;
  std::uint32_t custom_mode = 0;
  std::uint8_t type = 0;
  std::uint8_t autopilot = 0;
  std::uint8_t base_mode = 0;
  std::uint8_t system_status = 0;  // MAV_STATE
  std::uint8_t mavlink_version = kMavlinkVersion;
};

/// ATTITUDE_QUATERNION (31): q1..q4 = w, x, y, z of FRD body in NED.
struct AttitudeQuaternion {
  static constexpr std::uint32_t kId = 31;
  static constexpr std::uint8_t kCrcExtra = 246;
  static constexpr std::uint8_t kMinBytes = 32;
  static constexpr std::uint8_t kMaxBytes = 48;
  std::uint32_t time_boot_ms = 0;
  float q1 = 1.0F;
  float q2 = 0.0F;
  float q3 = 0.0F;
  float q4 = 0.0F;
  float rollspeed = 0.0F;  // rad/s, FRD
  float pitchspeed = 0.0F;
  float yawspeed = 0.0F;
  std::array<float, 4> repr_offset_q{};  // extension
};

/// LOCAL_POSITION_NED (32).
struct LocalPositionNed {
  static constexpr std::uint32_t kId = 32;
  static constexpr std::uint8_t kCrcExtra = 185;
  static constexpr std::uint8_t kMinBytes = 28;
  static constexpr std::uint8_t kMaxBytes = 28;
  std::uint32_t time_boot_ms = 0;
  float x = 0.0F;  // m, NED
  float y = 0.0F;
  float z = 0.0F;
  float vx = 0.0F;  // m/s, NED
  float vy = 0.0F;
  float vz = 0.0F;
};

/// COMMAND_LONG (76).
struct CommandLong {
  static constexpr std::uint32_t kId = 76;
  static constexpr std::uint8_t kCrcExtra = 152;
  static constexpr std::uint8_t kMinBytes = 33;
  static constexpr std::uint8_t kMaxBytes = 33;
  std::array<float, 7> param{};  // param1 .. param7
  std::uint16_t command = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint8_t confirmation = 0;
};

/// COMMAND_ACK (77).
struct CommandAck {
  static constexpr std::uint32_t kId = 77;
  static constexpr std::uint8_t kCrcExtra = 143;
  static constexpr std::uint8_t kMinBytes = 3;
  static constexpr std::uint8_t kMaxBytes = 10;
  std::uint16_t command = 0;
  std::uint8_t result = 0;  // MAV_RESULT
  // extensions
  std::uint8_t progress = 0;
  std::int32_t result_param2 = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
};

/// SET_POSITION_TARGET_LOCAL_NED (84) and POSITION_TARGET_LOCAL_NED (85) share their fields.
struct PositionTargetFields {
  std::uint32_t time_boot_ms = 0;
  float x = 0.0F;  // m, in coordinate_frame (LOCAL_NED)
  float y = 0.0F;
  float z = 0.0F;
  float vx = 0.0F;
  float vy = 0.0F;
  float vz = 0.0F;
  float afx = 0.0F;
  float afy = 0.0F;
  float afz = 0.0F;
  float yaw = 0.0F;  // rad, NED (clockwise from north)
  float yaw_rate = 0.0F;
  std::uint16_t type_mask = 0;  // POSITION_TARGET_TYPEMASK: a set bit means "ignore"
  std::uint8_t coordinate_frame = kMavFrameLocalNed;
};

struct SetPositionTargetLocalNed : PositionTargetFields {
  static constexpr std::uint32_t kId = 84;
  static constexpr std::uint8_t kCrcExtra = 143;
  static constexpr std::uint8_t kMinBytes = 53;
  static constexpr std::uint8_t kMaxBytes = 53;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
};

struct PositionTargetLocalNed : PositionTargetFields {
  static constexpr std::uint32_t kId = 85;
  static constexpr std::uint8_t kCrcExtra = 140;
  static constexpr std::uint8_t kMinBytes = 51;
  static constexpr std::uint8_t kMaxBytes = 51;
};

/// TIMESYNC (111): tc1 == 0 is a request; both in ns.
struct Timesync {
  static constexpr std::uint32_t kId = 111;
  static constexpr std::uint8_t kCrcExtra = 34;
  static constexpr std::uint8_t kMinBytes = 16;
  static constexpr std::uint8_t kMaxBytes = 18;
  std::int64_t tc1 = 0;
  std::int64_t ts1 = 0;
  std::uint8_t target_system = 0;  // extension
  std::uint8_t target_component = 0;
};

/// CAMERA_TRIGGER (112).
struct CameraTriggerMsg {
  static constexpr std::uint32_t kId = 112;
  static constexpr std::uint8_t kCrcExtra = 174;
  static constexpr std::uint8_t kMinBytes = 12;
  static constexpr std::uint8_t kMaxBytes = 12;
  std::uint64_t time_usec = 0;
  std::uint32_t seq = 0;
};

/// STATUSTEXT (253): text is not NUL-terminated when all 50 characters are used.
struct StatusText {
  static constexpr std::uint32_t kId = 253;
  static constexpr std::uint8_t kCrcExtra = 83;
  static constexpr std::uint8_t kMinBytes = 51;
  static constexpr std::uint8_t kMaxBytes = 54;
  static constexpr std::size_t kTextBytes = 50;
  std::uint8_t severity = 6;  // MAV_SEVERITY
  std::array<char, kTextBytes> text{};
  std::uint16_t id = 0;  // extensions
  std::uint8_t chunk_seq = 0;
  /// Length of text up to the first NUL (at most 50).
  [[nodiscard]] std::size_t text_length() const;
};

/// ODOMETRY (331). Covariances: upper-right triangle, row-major; NaN in element 0 = unknown.
struct Odometry {
  static constexpr std::uint32_t kId = 331;
  static constexpr std::uint8_t kCrcExtra = 91;
  static constexpr std::uint8_t kMinBytes = 230;
  static constexpr std::uint8_t kMaxBytes = 233;
  std::uint64_t time_usec = 0;
  float x = 0.0F;  // m, in frame_id
  float y = 0.0F;
  float z = 0.0F;
  std::array<float, 4> q{1.0F, 0.0F, 0.0F, 0.0F};  // w, x, y, z: child (body) to frame_id
  float vx = 0.0F;                                 // m/s, in child_frame_id
  float vy = 0.0F;
  float vz = 0.0F;
  float rollspeed = 0.0F;
  float pitchspeed = 0.0F;
  float yawspeed = 0.0F;
  std::array<float, 21> pose_covariance{};
  std::array<float, 21> velocity_covariance{};
  std::uint8_t frame_id = kMavFrameLocalNed;
  std::uint8_t child_frame_id = kMavFrameBodyFrd;
  // extensions
  std::uint8_t reset_counter = 0;
  std::uint8_t estimator_type = 0;
  std::int8_t quality = 0;  // -1 failed, 0 unknown, 1..100
};

/// Largest payload of a MAVLink 2 frame.
inline constexpr std::size_t kMaxPayloadBytes = 255;
using PayloadBuffer = std::array<std::uint8_t, kMaxPayloadBytes>;

std::size_t encode_payload(const Heartbeat& m, PayloadBuffer& out);
std::size_t encode_payload(const AttitudeQuaternion& m, PayloadBuffer& out);
std::size_t encode_payload(const LocalPositionNed& m, PayloadBuffer& out);
std::size_t encode_payload(const CommandLong& m, PayloadBuffer& out);
std::size_t encode_payload(const CommandAck& m, PayloadBuffer& out);
std::size_t encode_payload(const SetPositionTargetLocalNed& m, PayloadBuffer& out);
std::size_t encode_payload(const PositionTargetLocalNed& m, PayloadBuffer& out);
std::size_t encode_payload(const Timesync& m, PayloadBuffer& out);
std::size_t encode_payload(const CameraTriggerMsg& m, PayloadBuffer& out);
std::size_t encode_payload(const StatusText& m, PayloadBuffer& out);
std::size_t encode_payload(const Odometry& m, PayloadBuffer& out);

void decode_payload(const PayloadBuffer& in, Heartbeat& m);
void decode_payload(const PayloadBuffer& in, AttitudeQuaternion& m);
void decode_payload(const PayloadBuffer& in, LocalPositionNed& m);
void decode_payload(const PayloadBuffer& in, CommandLong& m);
void decode_payload(const PayloadBuffer& in, CommandAck& m);
void decode_payload(const PayloadBuffer& in, SetPositionTargetLocalNed& m);
void decode_payload(const PayloadBuffer& in, PositionTargetLocalNed& m);
void decode_payload(const PayloadBuffer& in, Timesync& m);
void decode_payload(const PayloadBuffer& in, CameraTriggerMsg& m);
void decode_payload(const PayloadBuffer& in, StatusText& m);
void decode_payload(const PayloadBuffer& in, Odometry& m);

}  // namespace saflip::drivers::mavlink
