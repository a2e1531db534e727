#include "saflip/mavlink/messages.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

namespace saflip::drivers::mavlink {
namespace {

// MAVLink is little-endian on the wire; so are the flight computers saflip targets (x86-64,
// aarch64), so a field is one memcpy.
static_assert(std::endian::native == std::endian::little, "the MAVLink codec assumes a little-endian host");

template <typename T>
void put(PayloadBuffer& out, std::size_t offset, T v) {
  std::memcpy(out.data() + offset, &v, sizeof v);
}
template <typename T>
void get(const PayloadBuffer& in, std::size_t offset, T& v) {
  std::memcpy(&v, in.data() + offset, sizeof v);
}
template <typename T, std::size_t N>
void put_array(PayloadBuffer& out, std::size_t offset, const std::array<T, N>& v) {
  std::memcpy(out.data() + offset, v.data(), sizeof(T) * N);
}
template <typename T, std::size_t N>
void get_array(const PayloadBuffer& in, std::size_t offset, std::array<T, N>& v) {
  std::memcpy(v.data(), in.data() + offset, sizeof(T) * N);
}

// Both position-target messages: the shared fields take bytes 0..49.
void put_target(PayloadBuffer& out, const PositionTargetFields& m) {
  put(out, 0, m.time_boot_ms);
  put(out, 4, m.x);
  put(out, 8, m.y);
  put(out, 12, m.z);
  put(out, 16, m.vx);
  put(out, 20, m.vy);
  put(out, 24, m.vz);
  put(out, 28, m.afx);
  put(out, 32, m.afy);
  put(out, 36, m.afz);
  put(out, 40, m.yaw);
  put(out, 44, m.yaw_rate);
  put(out, 48, m.type_mask);
}
void get_target(const PayloadBuffer& in, PositionTargetFields& m) {
  get(in, 0, m.time_boot_ms);
  get(in, 4, m.x);
  get(in, 8, m.y);
  get(in, 12, m.z);
  get(in, 16, m.vx);
  get(in, 20, m.vy);
  get(in, 24, m.vz);
  get(in, 28, m.afx);
  get(in, 32, m.afy);
  get(in, 36, m.afz);
  get(in, 40, m.yaw);
  get(in, 44, m.yaw_rate);
  get(in, 48, m.type_mask);
}

template <typename M>
constexpr MessageInfo info_of(const char* name) {
  return MessageInfo{M::kId, M::kCrcExtra, M::kMinBytes, M::kMaxBytes, name};
}

constexpr std::array<MessageInfo, 11> kMessages = {
    info_of<Heartbeat>("HEARTBEAT"),
    info_of<AttitudeQuaternion>("ATTITUDE_QUATERNION"),
    info_of<LocalPositionNed>("LOCAL_POSITION_NED"),
    info_of<CommandLong>("COMMAND_LONG"),
    info_of<CommandAck>("COMMAND_ACK"),
    info_of<SetPositionTargetLocalNed>("SET_POSITION_TARGET_LOCAL_NED"),
    info_of<PositionTargetLocalNed>("POSITION_TARGET_LOCAL_NED"),
    info_of<Timesync>("TIMESYNC"),
    info_of<CameraTriggerMsg>("CAMERA_TRIGGER"),
    info_of<StatusText>("STATUSTEXT"),
    info_of<Odometry>("ODOMETRY"),
};

}  // namespace

const MessageInfo* message_info(std::uint32_t msgid) {
  for (const MessageInfo& m : kMessages) {
    if (m.id == msgid) {
      return &m;
    }
  }
  return nullptr;
}

std::span<const MessageInfo> known_messages() {
  return kMessages;
}

std::size_t StatusText::text_length() const {
  const auto* end = std::find(text.begin(), text.end(), '\0');
  return static_cast<std::size_t>(end - text.begin());
}

std::size_t encode_payload(const Heartbeat& m, PayloadBuffer& out) {
  put(out, 0, m.custom_mode);
  put(out, 4, m.type);
  put(out, 5, m.autopilot);
  put(out, 6, m.base_mode);
  put(out, 7, m.system_status);
  put(out, 8, m.mavlink_version);
  return Heartbeat::kMaxBytes;
}
void decode_payload(const PayloadBuffer& in, Heartbeat& m) {
  get(in, 0, m.custom_mode);
  get(in, 4, m.type);
  get(in, 5, m.autopilot);
  get(in, 6, m.base_mode);
  get(in, 7, m.system_status);
  get(in, 8, m.mavlink_version);
}

std::size_t encode_payload(const AttitudeQuaternion& m, PayloadBuffer& out) {
  put(out, 0, m.time_boot_ms);
  put(out, 4, m.q1);
  put(out, 8, m.q2);
  put(out, 12, m.q3);
  put(out, 16, m.q4);
  put(out, 20, m.rollspeed);
  put(out, 24, m.pitchspeed);
  put(out, 28, m.yawspeed);
  put_array(out, 32, m.repr_offset_q);
  return AttitudeQuaternion::kMaxBytes;
}
void decode_payload(const PayloadBuffer& in, AttitudeQuaternion& m) {
  get(in, 0, m.time_boot_ms);
  get(in, 4, m.q1);
  get(in, 8, m.q2);
  get(in, 12, m.q3);
  get(in, 16, m.q4);
  get(in, 20, m.rollspeed);
  get(in, 24, m.pitchspeed);
  get(in, 28, m.yawspeed);
  get_array(in, 32, m.repr_offset_q);
}

std::size_t encode_payload(const LocalPositionNed& m, PayloadBuffer& out) {
  put(out, 0, m.time_boot_ms);
  put(out, 4, m.x);
  put(out, 8, m.y);
  put(out, 12, m.z);
  put(out, 16, m.vx);
  put(out, 20, m.vy);
  put(out, 24, m.vz);
  return LocalPositionNed::kMaxBytes;
}
void decode_payload(const PayloadBuffer& in, LocalPositionNed& m) {
  get(in, 0, m.time_boot_ms);
  get(in, 4, m.x);
  get(in, 8, m.y);
  get(in, 12, m.z);
  get(in, 16, m.vx);
  get(in, 20, m.vy);
  get(in, 24, m.vz);
}

std::size_t encode_payload(const CommandLong& m, PayloadBuffer& out) {
  put_array(out, 0, m.param);
  put(out, 28, m.command);
  put(out, 30, m.target_system);
  put(out, 31, m.target_component);
  put(out, 32, m.confirmation);
  return CommandLong::kMaxBytes;
}
void decode_payload(const PayloadBuffer& in, CommandLong& m) {
  get_array(in, 0, m.param);
  get(in, 28, m.command);
  get(in, 30, m.target_system);
  get(in, 31, m.target_component);
  get(in, 32, m.confirmation);
}

std::size_t encode_payload(const CommandAck& m, PayloadBuffer& out) {
  put(out, 0, m.command);
  put(out, 2, m.result);
  put(out, 3, m.progress);
  put(out, 4, m.result_param2);
  put(out, 8, m.target_system);
  put(out, 9, m.target_component);
  return CommandAck::kMaxBytes;
}
void decode_payload(const PayloadBuffer& in, CommandAck& m) {
  get(in, 0, m.command);
  get(in, 2, m.result);
  get(in, 3, m.progress);
  get(in, 4, m.result_param2);
  get(in, 8, m.target_system);
  get(in, 9, m.target_component);
}

std::size_t encode_payload(const SetPositionTargetLocalNed& m, PayloadBuffer& out) {
  put_target(out, m);
  put(out, 50, m.target_system);
  put(out, 51, m.target_component);
  put(out, 52, m.coordinate_frame);
  return SetPositionTargetLocalNed::kMaxBytes;
}
void decode_payload(const PayloadBuffer& in, SetPositionTargetLocalNed& m) {
  get_target(in, m);
  get(in, 50, m.target_system);
  get(in, 51, m.target_component);
  get(in, 52, m.coordinate_frame);
}

std::size_t encode_payload(const PositionTargetLocalNed& m, PayloadBuffer& out) {
  put_target(out, m);
  put(out, 50, m.coordinate_frame);
  return PositionTargetLocalNed::kMaxBytes;
}
void decode_payload(const PayloadBuffer& in, PositionTargetLocalNed& m) {
  get_target(in, m);
  get(in, 50, m.coordinate_frame);
}

std::size_t encode_payload(const Timesync& m, PayloadBuffer& out) {
  put(out, 0, m.tc1);
  put(out, 8, m.ts1);
  put(out, 16, m.target_system);
  put(out, 17, m.target_component);
  return Timesync::kMaxBytes;
}
void decode_payload(const PayloadBuffer& in, Timesync& m) {
  get(in, 0, m.tc1);
  get(in, 8, m.ts1);
  get(in, 16, m.target_system);
  get(in, 17, m.target_component);
}

std::size_t encode_payload(const CameraTriggerMsg& m, PayloadBuffer& out) {
  put(out, 0, m.time_usec);
  put(out, 8, m.seq);
  return CameraTriggerMsg::kMaxBytes;
}
void decode_payload(const PayloadBuffer& in, CameraTriggerMsg& m) {
  get(in, 0, m.time_usec);
  get(in, 8, m.seq);
}

std::size_t encode_payload(const StatusText& m, PayloadBuffer& out) {
  put(out, 0, m.severity);
  put_array(out, 1, m.text);
  put(out, 51, m.id);
  put(out, 53, m.chunk_seq);
  return StatusText::kMaxBytes;
}
void decode_payload(const PayloadBuffer& in, StatusText& m) {
  get(in, 0, m.severity);
  get_array(in, 1, m.text);
  get(in, 51, m.id);
  get(in, 53, m.chunk_seq);
}

std::size_t encode_payload(const Odometry& m, PayloadBuffer& out) {
  put(out, 0, m.time_usec);
  put(out, 8, m.x);
  put(out, 12, m.y);
  put(out, 16, m.z);
  put_array(out, 20, m.q);
  put(out, 36, m.vx);
  put(out, 40, m.vy);
  put(out, 44, m.vz);
  put(out, 48, m.rollspeed);
  put(out, 52, m.pitchspeed);
  put(out, 56, m.yawspeed);
  put_array(out, 60, m.pose_covariance);
  put_array(out, 144, m.velocity_covariance);
  put(out, 228, m.frame_id);
  put(out, 229, m.child_frame_id);
  put(out, 230, m.reset_counter);
  put(out, 231, m.estimator_type);
  put(out, 232, m.quality);
  return Odometry::kMaxBytes;
}
void decode_payload(const PayloadBuffer& in, Odometry& m) {
  get(in, 0, m.time_usec);
  get(in, 8, m.x);
  get(in, 12, m.y);
  get(in, 16, m.z);
  get_array(in, 20, m.q);
  get(in, 36, m.vx);
  get(in, 40, m.vy);
  get(in, 44, m.vz);
  get(in, 48, m.rollspeed);
  get(in, 52, m.pitchspeed);
  get(in, 56, m.yawspeed);
  get_array(in, 60, m.pose_covariance);
  get_array(in, 144, m.velocity_covariance);
  get(in, 228, m.frame_id);
  get(in, 229, m.child_frame_id);
  get(in, 230, m.reset_counter);
  get(in, 231, m.estimator_type);
  get(in, 232, m.quality);
}

}  // namespace saflip::drivers::mavlink
