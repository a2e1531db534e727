#pragma once
// Field-by-field access to the codec's messages, in the XML's declaration order and with the
// XML's names, for tools and tests (`saflip mavlink dump`, the golden and interoperation tests):
//   for_each_field(msg, [](const char* name, auto& value) { ... });
// value is a reference to the field (const when msg is const): an integer, a float, a
// std::array<float, N> or STATUSTEXT's std::array<char, 50>.
// visit_frame(frame, fn) decodes a frame into its message and calls fn(msg).
// Header-only, no allocation, O(fields), any thread.

#include <concepts>
#include <type_traits>

#include "saflip/mavlink/frame.hpp"
#include "saflip/mavlink/messages.hpp"

namespace saflip::drivers::mavlink {

template <typename Self, typename M>
concept MessageRef = std::same_as<std::remove_const_t<Self>, M>;

template <typename Self, typename F>
requires MessageRef<Self, Heartbeat>
void for_each_field(Self& m, F&& f) {
  f("type", m.type);
  f("autopilot", m.autopilot);
  f("base_mode", m.base_mode);
  f("custom_mode", m.custom_mode);
  f("system_status", m.system_status);
  f("mavlink_version", m.mavlink_version);
}

template <typename Self, typename F>
requires MessageRef<Self, AttitudeQuaternion>
void for_each_field(Self& m, F&& f) {
  f("time_boot_ms", m.time_boot_ms);
  f("q1", m.q1);
  f("q2", m.q2);
  f("q3", m.q3);
  f("q4", m.q4);
  f("rollspeed", m.rollspeed);
  f("pitchspeed", m.pitchspeed);
  f("yawspeed", m.yawspeed);
  f("repr_offset_q", m.repr_offset_q);
}

template <typename Self, typename F>
requires MessageRef<Self, LocalPositionNed>
void for_each_field(Self& m, F&& f) {
  f("time_boot_ms", m.time_boot_ms);
  f("x", m.x);
  f("y", m.y);
  f("z", m.z);
  f("vx", m.vx);
  f("vy", m.vy);
  f("vz", m.vz);
}

template <typename Self, typename F>
requires MessageRef<Self, CommandLong>
void for_each_field(Self& m, F&& f) {
  f("target_system", m.target_system);
  f("target_component", m.target_component);
  f("command", m.command);
  f("confirmation", m.confirmation);
  f("param1", m.param[0]);
  f("param2", m.param[1]);
  f("param3", m.param[2]);
  f("param4", m.param[3]);
  f("param5", m.param[4]);
  f("param6", m.param[5]);
  f("param7", m.param[6]);
}

template <typename Self, typename F>
requires MessageRef<Self, CommandAck>
void for_each_field(Self& m, F&& f) {
  f("command", m.command);
  f("result", m.result);
  f("progress", m.progress);
  f("result_param2", m.result_param2);
  f("target_system", m.target_system);
  f("target_component", m.target_component);
}

template <typename Self, typename F>
void for_each_target_field(Self& m, F&& f) {
  f("x", m.x);
  f("y", m.y);
  f("z", m.z);
  f("vx", m.vx);
  f("vy", m.vy);
  f("vz", m.vz);
  f("afx", m.afx);
  f("afy", m.afy);
  f("afz", m.afz);
  f("yaw", m.yaw);
  f("yaw_rate", m.yaw_rate);
}

template <typename Self, typename F>
requires MessageRef<Self, SetPositionTargetLocalNed>
void for_each_field(Self& m, F&& f) {
  f("time_boot_ms", m.time_boot_ms);
  f("target_system", m.target_system);
  f("target_component", m.target_component);
  f("coordinate_frame", m.coordinate_frame);
  f("type_mask", m.type_mask);
  for_each_target_field(m, f);
}

template <typename Self, typename F>
requires MessageRef<Self, PositionTargetLocalNed>
void for_each_field(Self& m, F&& f) {
  f("time_boot_ms", m.time_boot_ms);
  f("coordinate_frame", m.coordinate_frame);
  f("type_mask", m.type_mask);
  for_each_target_field(m, f);
}

template <typename Self, typename F>
requires MessageRef<Self, Timesync>
void for_each_field(Self& m, F&& f) {
  f("tc1", m.tc1);
  f("ts1", m.ts1);
  f("target_system", m.target_system);
  f("target_component", m.target_component);
}

template <typename Self, typename F>
requires MessageRef<Self, CameraTriggerMsg>
void for_each_field(Self& m, F&& f) {
  f("time_usec", m.time_usec);
  f("seq", m.seq);
}

template <typename Self, typename F>
requires MessageRef<Self, StatusText>
void for_each_field(Self& m, F&& f) {
  f("severity", m.severity);
  f("text", m.text);
  f("id", m.id);
  f("chunk_seq", m.chunk_seq);
}

template <typename Self, typename F>
requires MessageRef<Self, Odometry>
void for_each_field(Self& m, F&& f) {
  f("time_usec", m.time_usec);
  f("frame_id", m.frame_id);
  f("child_frame_id", m.child_frame_id);
  f("x", m.x);
  f("y", m.y);
  f("z", m.z);
  f("q", m.q);
  f("vx", m.vx);
  f("vy", m.vy);
  f("vz", m.vz);
  f("rollspeed", m.rollspeed);
  f("pitchspeed", m.pitchspeed);
  f("yawspeed", m.yawspeed);
  f("pose_covariance", m.pose_covariance);
  f("velocity_covariance", m.velocity_covariance);
  f("reset_counter", m.reset_counter);
  f("estimator_type", m.estimator_type);
  f("quality", m.quality);
}

/// Calls fn(M&) with a default-constructed message of the type whose id is `msgid`; false when
/// the codec does not know it.
template <typename F>
bool with_message_type(std::uint32_t msgid, F&& fn) {
  switch (msgid) {
    case Heartbeat::kId: {
      Heartbeat m;
      fn(m);
      return true;
    }
    case AttitudeQuaternion::kId: {
      AttitudeQuaternion m;
      fn(m);
      return true;
    }
    case LocalPositionNed::kId: {
      LocalPositionNed m;
      fn(m);
      return true;
    }
    case CommandLong::kId: {
      CommandLong m;
      fn(m);
      return true;
    }
    case CommandAck::kId: {
      CommandAck m;
      fn(m);
      return true;
    }
    case SetPositionTargetLocalNed::kId: {
      SetPositionTargetLocalNed m;
      fn(m);
      return true;
    }
    case PositionTargetLocalNed::kId: {
      PositionTargetLocalNed m;
      fn(m);
      return true;
    }
    case Timesync::kId: {
      Timesync m;
      fn(m);
      return true;
    }
    case CameraTriggerMsg::kId: {
      CameraTriggerMsg m;
      fn(m);
      return true;
    }
    case StatusText::kId: {
      StatusText m;
      fn(m);
      return true;
    }
    case Odometry::kId: {
      Odometry m;
      fn(m);
      return true;
    }
    default:
      return false;
  }
}

/// Decodes `frame` into its message and calls fn(const M&). False for an id the codec does not
/// know (the parser never hands those out).
template <typename F>
bool visit_frame(const Frame& frame, F&& fn) {
  return with_message_type(frame.msgid, [&](auto& m) {
    decode_payload(frame.payload, m);
    fn(static_cast<const std::remove_reference_t<decltype(m)>&>(m));
  });
}

}  // namespace saflip::drivers::mavlink
