#include "saflip/mavlink_link/mavlink_autopilot.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>

#include "saflip/core/frames.hpp"

namespace saflip::drivers::mavlink_link {
namespace mv = drivers::mavlink;

namespace {

constexpr int kMaxBatchesPerPoll = 4;             // bounds poll(): 4 x the transport's batch
constexpr std::uint8_t kPx4MainModeOffboard = 6;  // PX4 px4_custom_mode.h, main_mode in bits 16-23
constexpr std::uint32_t kCopterModeGuided = 4;    // ardupilotmega.xml COPTER_MODE_GUIDED

std::int64_t period_ns(double rate_hz) {
  return rate_hz > 0.0 ? static_cast<std::int64_t>(std::llround(1e9 / rate_hz)) : 0;
}

bool finite(float v) {
  return std::isfinite(v);
}

// Next due time of a fixed-rate stream that just fired at now_ns: one period on from the slot it
// was due in, or from now when the caller fell behind by more than a period (no catch-up bursts).
std::int64_t advance(std::int64_t due_ns, std::int64_t period, std::int64_t now_ns) {
  const std::int64_t next = due_ns + period;
  return next > now_ns ? next : now_ns + period;
}

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

}  // namespace

const char* link_event_name(LinkEventKind k) {
  switch (k) {
    case LinkEventKind::kPeerLearned:
      return "peer_learned";
    case LinkEventKind::kAutopilotFound:
      return "autopilot_found";
    case LinkEventKind::kModeChanged:
      return "mode_changed";
    case LinkEventKind::kCommandAck:
      return "command_ack";
    case LinkEventKind::kCameraTrigger:
      return "camera_trigger";
    case LinkEventKind::kPoseReset:
      return "pose_reset";
    case LinkEventKind::kTimesync:
      return "timesync";
  }
  return "unknown";
}

MavlinkAutopilot::MavlinkAutopilot(const MavlinkAutopilotConfig& cfg, Transport& transport)
    : cfg_(cfg),
      transport_(transport),
      writer_(cfg.sysid, cfg.compid),
      setpoint_period_ns_(period_ns(cfg.setpoint_rate_hz)),
      heartbeat_period_ns_(period_ns(cfg.heartbeat_rate_hz)),
      timesync_period_ns_(period_ns(cfg.timesync_rate_hz)) {
  if (cfg.signing_key) {
    parser_.set_signing_key(*cfg.signing_key);
    writer_.set_signing(*cfg.signing_key, 0);
  }
  if (cfg.autopilot_sysid != 0) {
    autopilot_sysid_ = cfg.autopilot_sysid;
    autopilot_compid_ = cfg.autopilot_compid;
  }
}

template <typename M>
bool MavlinkAutopilot::send_message(const M& m) {
  std::uint64_t ts = 0;
  if (cfg_.signing_key) {
    // Signing timestamps must increase from frame to frame, whatever the wall clock does.
    ts = std::max(last_signing_ts_ + 1, mv::signing_timestamp_from_unix_ns(realtime_ns()));
    last_signing_ts_ = ts;
  }
  const std::size_t n = writer_.write(m, tx_, ts);
  if (n == 0 || !transport_.send(std::span<const std::uint8_t>(tx_.data(), n))) {
    ++counters_.send_failed;
    return false;
  }
  ++counters_.frames_sent;
  return true;
}

int MavlinkAutopilot::poll(std::int64_t now_ns) {
  last_now_ns_ = now_ns;
  int accepted = 0;
  for (int batch = 0; batch < kMaxBatchesPerPoll; ++batch) {
    const int n = transport_.receive();
    if (n <= 0) {
      break;
    }
    for (int i = 0; i < n; ++i) {
      const RxChunk chunk = transport_.chunk(static_cast<std::size_t>(i));
      std::span<const std::uint8_t> bytes = chunk.bytes;
      for (;;) {
        const mv::ParseEvent ev = parser_.parse(bytes, frame_);
        if (ev == mv::ParseEvent::kNeedMore) {
          break;
        }
        if (ev == mv::ParseEvent::kFrame) {
          ++accepted;
          handle(frame_, chunk);
        }
      }
      if (chunk.datagram) {
        parser_.end_of_datagram();
      }
    }
  }
  return accepted;
}

bool MavlinkAutopilot::from_autopilot(const mv::Frame& f) const {
  return autopilot_sysid_ != 0 && f.sysid == autopilot_sysid_ && f.compid == autopilot_compid_;
}

void MavlinkAutopilot::handle(const mv::Frame& f, const RxChunk& chunk) {
  switch (f.msgid) {
    case mv::Heartbeat::kId:
      on_heartbeat(f, chunk);
      return;
    case mv::CommandAck::kId:
    case mv::CameraTriggerMsg::kId:
      // The camera answers from its own component of the autopilot's system.
      if (autopilot_sysid_ == 0 || f.sysid != autopilot_sysid_) {
        ++counters_.from_other_systems;
        return;
      }
      if (f.msgid == mv::CommandAck::kId) {
        on_command_ack(f, chunk.t_ns);
      } else {
        on_camera_trigger(f, chunk.t_ns);
      }
      return;
    default:
      break;
  }
  if (!from_autopilot(f)) {
    ++counters_.from_other_systems;
    return;
  }
  switch (f.msgid) {
    case mv::Odometry::kId:
      on_odometry(f, chunk.t_ns);
      break;
    case mv::LocalPositionNed::kId:
      on_local_position(f, chunk.t_ns);
      break;
    case mv::AttitudeQuaternion::kId:
      on_attitude(f, chunk.t_ns);
      break;
    case mv::Timesync::kId:
      on_timesync(f, chunk.t_ns);
      break;
    default:
      break;  // known to the codec, nothing for the companion to do (tools decode them)
  }
}

void MavlinkAutopilot::on_heartbeat(const mv::Frame& f, const RxChunk& chunk) {
  mv::Heartbeat hb;
  mv::decode_payload(f.payload, hb);
  // Only a flight controller's heartbeat counts (not a ground station's, a camera's or another
  // companion's): MAV_AUTOPILOT_INVALID marks everything that is not one.
  if (hb.autopilot == mv::kMavAutopilotInvalid) {
    ++counters_.from_other_systems;
    return;
  }
  if (autopilot_sysid_ == 0) {
    autopilot_sysid_ = f.sysid;
    autopilot_compid_ = f.compid;
  }
  if (!from_autopilot(f)) {
    ++counters_.from_other_systems;
    return;
  }
  if (transport_.learn_peer(chunk)) {
    LinkEvent e;
    e.kind = LinkEventKind::kPeerLearned;
    e.t_ns = chunk.t_ns;
    e.sysid = f.sysid;
    e.compid = f.compid;
    e.ip = chunk.src_ip;
    e.port = chunk.src_port;
    push_event(e);
  }
  hal::AutopilotStatus s;
  s.heard = true;
  s.last_heartbeat_t_ns = chunk.t_ns;
  s.custom_mode = hb.custom_mode;
  s.system_status = hb.system_status;
  s.armed = (hb.base_mode & mv::kMavModeFlagSafetyArmed) != 0;
  if (hb.autopilot == mv::kMavAutopilotPx4) {
    s.kind = hal::AutopilotKind::kPx4;
    s.companion_mode = ((hb.custom_mode >> 16U) & 0xFFU) == kPx4MainModeOffboard;
  } else if (hb.autopilot == mv::kMavAutopilotArduPilotMega) {
    s.kind = hal::AutopilotKind::kArduPilot;
    s.companion_mode = hb.custom_mode == kCopterModeGuided;
  } else {
    s.kind = hal::AutopilotKind::kOther;
    s.companion_mode = false;
  }
  const bool first = !status_.heard;
  const bool changed =
      first || s.custom_mode != status_.custom_mode || s.armed != status_.armed || s.kind != status_.kind;
  status_ = s;
  LinkEvent e;
  e.t_ns = chunk.t_ns;
  e.sysid = f.sysid;
  e.compid = f.compid;
  e.autopilot_kind = s.kind;
  e.custom_mode = s.custom_mode;
  e.armed = s.armed;
  e.companion_mode = s.companion_mode;
  if (first) {
    e.kind = LinkEventKind::kAutopilotFound;
    push_event(e);
  }
  if (changed) {
    e.kind = LinkEventKind::kModeChanged;
    push_event(e);
  }
}

void MavlinkAutopilot::on_command_ack(const mv::Frame& f, std::int64_t t_ns) {
  mv::CommandAck m;
  mv::decode_payload(f.payload, m);
  // An ACK addressed to someone else (a ground station) is not ours; 0 means "not filled in".
  if ((m.target_system != 0 && m.target_system != cfg_.sysid) ||
      (m.target_component != 0 && m.target_component != cfg_.compid)) {
    ++counters_.from_other_systems;
    return;
  }
  LinkEvent e;
  e.kind = LinkEventKind::kCommandAck;
  e.t_ns = t_ns;
  e.sysid = f.sysid;
  e.compid = f.compid;
  e.command = m.command;
  e.result = m.result;
  push_event(e);
}

void MavlinkAutopilot::on_camera_trigger(const mv::Frame& f, std::int64_t t_ns) {
  mv::CameraTriggerMsg m;
  mv::decode_payload(f.payload, m);
  LinkEvent e;
  e.kind = LinkEventKind::kCameraTrigger;
  e.t_ns = t_ns;
  e.sysid = f.sysid;
  e.compid = f.compid;
  e.camera_seq = m.seq;
  e.time_usec = m.time_usec;
  push_event(e);
}

void MavlinkAutopilot::on_odometry(const mv::Frame& f, std::int64_t t_ns) {
  mv::Odometry m;
  mv::decode_payload(f.payload, m);
  if (m.frame_id != mv::kMavFrameLocalNed || m.child_frame_id != mv::kMavFrameBodyFrd) {
    ++counters_.pose_wrong_frame;
    return;
  }
  const float qn = (m.q[0] * m.q[0]) + (m.q[1] * m.q[1]) + (m.q[2] * m.q[2]) + (m.q[3] * m.q[3]);
  const bool ok = m.quality != -1 && finite(m.x) && finite(m.y) && finite(m.z) && finite(m.vx) && finite(m.vy) &&
                  finite(m.vz) && std::isfinite(qn) && qn > 0.25F && qn < 4.0F;
  if (!ok) {
    ++counters_.pose_invalid;
    return;
  }
  const Eigen::Quaterniond q_ned_frd = core::quat_from_mavlink(m.q);
  hal::PoseEstimate e;
  e.t_ns = t_ns;
  e.pose.p_map_m = core::ned_to_enu(Eigen::Vector3d(m.x, m.y, m.z));
  e.pose.q_map_base = core::q_ned_frd_to_q_enu_flu(q_ned_frd);
  // ODOMETRY's velocity is in child_frame_id (body FRD): rotate it into NED, then ENU.
  e.v_map_m_s = core::ned_to_enu(q_ned_frd * Eigen::Vector3d(m.vx, m.vy, m.vz));
  const bool counter_changed = have_reset_counter_ && m.reset_counter != last_reset_counter_;
  have_reset_counter_ = true;
  last_reset_counter_ = m.reset_counter;
  publish_pose(e, counter_changed);
}

void MavlinkAutopilot::on_local_position(const mv::Frame& f, std::int64_t t_ns) {
  mv::LocalPositionNed m;
  mv::decode_payload(f.payload, m);
  if (!(finite(m.x) && finite(m.y) && finite(m.z) && finite(m.vx) && finite(m.vy) && finite(m.vz))) {
    ++counters_.pose_invalid;
    return;
  }
  if (have_lpn_ && !lpn_used_) {
    ++counters_.pose_unpaired;  // replaced before an attitude close enough in time came
  }
  lpn_ = m;
  have_lpn_ = true;
  lpn_used_ = false;
  try_pair(t_ns);
}

void MavlinkAutopilot::on_attitude(const mv::Frame& f, std::int64_t t_ns) {
  mv::AttitudeQuaternion m;
  mv::decode_payload(f.payload, m);
  const float qn = (m.q1 * m.q1) + (m.q2 * m.q2) + (m.q3 * m.q3) + (m.q4 * m.q4);
  if (!std::isfinite(qn) || qn < 0.25F || qn > 4.0F) {
    ++counters_.pose_invalid;
    return;
  }
  if (have_att_ && !att_used_) {
    ++counters_.pose_unpaired;
  }
  att_ = m;
  have_att_ = true;
  att_used_ = false;
  try_pair(t_ns);
}

void MavlinkAutopilot::try_pair(std::int64_t t_ns) {
  if (!have_lpn_ || !have_att_) {
    return;
  }
  // Paired by the autopilot's own clock: both carry time_boot_ms of the same estimator.
  const std::int64_t dt_ms =
      static_cast<std::int64_t>(lpn_.time_boot_ms) - static_cast<std::int64_t>(att_.time_boot_ms);
  if (std::abs(dt_ms) * 1'000'000 > cfg_.pair_window_ns) {
    return;  // the partner of the newer one may still come
  }
  lpn_used_ = true;
  att_used_ = true;
  hal::PoseEstimate e;
  e.t_ns = t_ns;
  e.pose.p_map_m = core::ned_to_enu(Eigen::Vector3d(lpn_.x, lpn_.y, lpn_.z));
  e.pose.q_map_base = core::q_ned_frd_to_q_enu_flu(core::quat_from_mavlink({att_.q1, att_.q2, att_.q3, att_.q4}));
  e.v_map_m_s = core::ned_to_enu(Eigen::Vector3d(lpn_.vx, lpn_.vy, lpn_.vz));
  publish_pose(e, false);
}

void MavlinkAutopilot::publish_pose(hal::PoseEstimate e, bool reset_by_counter) {
  std::uint32_t epoch = pose_.reset_epoch;
  if (have_pose_) {
    const double dt_s = std::clamp(static_cast<double>(e.t_ns - pose_.t_ns) * 1e-9, 0.0, 1.0);
    const Eigen::Vector3d predicted = pose_.pose.p_map_m + pose_.v_map_m_s * dt_s;
    const double jump_m = (e.pose.p_map_m - predicted).norm();
    if (reset_by_counter || jump_m > cfg_.reset_jump_m) {
      ++epoch;
      ++counters_.pose_resets;
      reset_t_ns_ = e.t_ns;
      // The stored reference was planned from the old estimate: drop it and hold where the new
      // estimate says the vehicle is until a reference of the new epoch comes.
      have_reference_ = false;
      hold_ = core::ViewPose{e.pose.p_map_m, e.pose.yaw_rad()};
      have_hold_ = true;
      LinkEvent ev;
      ev.kind = LinkEventKind::kPoseReset;
      ev.t_ns = e.t_ns;
      ev.sysid = autopilot_sysid_;
      ev.compid = autopilot_compid_;
      ev.reset_epoch = epoch;
      ev.jump_m = jump_m;
      push_event(ev);
    }
  }
  e.reset_epoch = epoch;
  e.valid = true;
  pose_ = e;
  have_pose_ = true;
  ++counters_.poses;
}

void MavlinkAutopilot::on_timesync(const mv::Frame& f, std::int64_t t_ns) {
  mv::Timesync m;
  mv::decode_payload(f.payload, m);
  if (m.tc1 == 0) {
    // A request: answer with our clock (CLOCK_MONOTONIC ns at arrival) and its ts1 echoed.
    mv::Timesync reply;
    reply.tc1 = t_ns;
    reply.ts1 = m.ts1;
    reply.target_system = f.sysid;
    reply.target_component = f.compid;
    if (send_message(reply)) {
      ++counters_.timesync_answered;
    }
    return;
  }
  if (last_timesync_sent_ns_ == 0 || m.ts1 != last_timesync_sent_ns_) {
    return;  // an answer to someone else's request, or to an older one of ours
  }
  const std::int64_t rtt = t_ns - m.ts1;
  if (rtt < 0) {
    return;
  }
  counters_.timesync_rtt_ns = rtt;
  counters_.timesync_offset_ns = m.tc1 - (m.ts1 + rtt / 2);
  last_timesync_sent_ns_ = 0;
  LinkEvent e;
  e.kind = LinkEventKind::kTimesync;
  e.t_ns = t_ns;
  e.sysid = f.sysid;
  e.compid = f.compid;
  e.offset_ns = counters_.timesync_offset_ns;
  e.rtt_ns = rtt;
  push_event(e);
}

void MavlinkAutopilot::push_event(const LinkEvent& e) {
  if (event_count_ == events_.size()) {
    ++counters_.events_overflow;  // the newest is lost; the queue keeps the oldest
    return;
  }
  events_[(event_head_ + event_count_) % events_.size()] = e;
  ++event_count_;
}

bool MavlinkAutopilot::pop_event(LinkEvent& out) {
  if (event_count_ == 0) {
    return false;
  }
  out = events_[event_head_];
  event_head_ = (event_head_ + 1) % events_.size();
  --event_count_;
  return true;
}

const LinkCounters& MavlinkAutopilot::counters() const {
  counters_.parser = parser_.counters();
  counters_.transport = transport_.counters();
  return counters_;
}

bool MavlinkAutopilot::latest(hal::PoseEstimate& out) {
  if (!have_pose_) {
    return false;
  }
  out = pose_;
  return true;
}

bool MavlinkAutopilot::send(const hal::Reference& ref) {
  if (!ref.pose.p_map_m.allFinite() || !std::isfinite(ref.pose.yaw_rad)) {
    ++counters_.references_invalid;
    return false;
  }
  if (reset_t_ns_ >= 0 && ref.t_ns <= reset_t_ns_) {
    ++counters_.references_refused;
    return false;
  }
  reference_ = ref;
  have_reference_ = true;
  return true;
}

bool MavlinkAutopilot::current_setpoint(core::ViewPose& out) const {
  if (have_reference_) {
    out = reference_.pose;
    return true;
  }
  if (have_hold_) {
    out = hold_;
    return true;
  }
  return false;
}

void MavlinkAutopilot::service(std::int64_t now_ns, const LinkHealth& health) {
  if (!started_) {
    started_ = true;
    t_start_ns_ = now_ns;
    next_heartbeat_ns_ = now_ns;
    next_setpoint_ns_ = now_ns;
    next_timesync_ns_ = now_ns;
  }
  if (heartbeat_period_ns_ > 0 && now_ns >= next_heartbeat_ns_) {
    mv::Heartbeat hb;
    hb.type = mv::kMavTypeOnboardController;
    hb.autopilot = mv::kMavAutopilotInvalid;
    hb.base_mode = 0;
    hb.custom_mode = 0;
    hb.system_status = static_cast<std::uint8_t>(health.state);
    if (send_message(hb)) {
      ++counters_.heartbeats_sent;
    }
    next_heartbeat_ns_ = advance(next_heartbeat_ns_, heartbeat_period_ns_, now_ns);
  }
  if (setpoint_period_ns_ > 0 && now_ns >= next_setpoint_ns_) {
    send_setpoint(now_ns);
    next_setpoint_ns_ = advance(next_setpoint_ns_, setpoint_period_ns_, now_ns);
  }
  if (timesync_period_ns_ > 0 && now_ns >= next_timesync_ns_ && autopilot_sysid_ != 0 && status_.heard) {
    mv::Timesync req;
    req.tc1 = 0;
    req.ts1 = now_ns;
    req.target_system = autopilot_sysid_;
    req.target_component = autopilot_compid_;
    if (send_message(req)) {
      last_timesync_sent_ns_ = now_ns;
      ++counters_.timesync_requests;
    }
    next_timesync_ns_ = advance(next_timesync_ns_, timesync_period_ns_, now_ns);
  }
}

void MavlinkAutopilot::send_setpoint(std::int64_t now_ns) {
  if (!have_reference_ && !have_hold_ && have_pose_) {
    // Nothing planned yet: hold where the vehicle was when the stream first had a pose (latched,
    // so the setpoint does not follow the estimate's drift).
    hold_ = core::ViewPose{pose_.pose.p_map_m, pose_.pose.yaw_rad()};
    have_hold_ = true;
  }
  core::ViewPose sp;
  if (!current_setpoint(sp)) {
    ++counters_.setpoints_no_pose;
    return;
  }
  const Eigen::Vector3d p_ned = core::enu_to_ned(sp.p_map_m);
  mv::SetPositionTargetLocalNed m;
  m.time_boot_ms = static_cast<std::uint32_t>((now_ns - t_start_ns_) / 1'000'000);
  m.target_system = autopilot_sysid_ != 0 ? autopilot_sysid_ : cfg_.autopilot_sysid;
  m.target_component = autopilot_sysid_ != 0 ? autopilot_compid_ : cfg_.autopilot_compid;
  m.coordinate_frame = mv::kMavFrameLocalNed;
  m.type_mask = mv::kTypeMaskPositionYaw;
  m.x = static_cast<float>(p_ned.x());
  m.y = static_cast<float>(p_ned.y());
  m.z = static_cast<float>(p_ned.z());
  m.yaw = static_cast<float>(core::yaw_enu_to_ned(sp.yaw_rad));
  if (send_message(m)) {
    ++counters_.setpoints_sent;
  }
}

bool MavlinkAutopilot::trigger(const hal::CaptureRequest& request) {
  mv::CommandLong m;
  m.command = mv::kMavCmdImageStartCapture;
  m.target_system = autopilot_sysid_ != 0 ? autopilot_sysid_ : cfg_.autopilot_sysid;
  m.target_component = cfg_.camera_compid;
  m.param[0] = 0.0F;  // camera id: 0 = all cameras of the component
  m.param[1] = 0.0F;  // interval: single image
  m.param[2] = 1.0F;  // total images
  m.param[3] = static_cast<float>(request.sequence);
  if (!send_message(m)) {
    return false;
  }
  ++counters_.captures_sent;
  return true;
}

bool MavlinkAutopilot::send_text(hal::TextSeverity severity, std::string_view text) {
  mv::StatusText m;
  m.severity = static_cast<std::uint8_t>(severity);
  const std::size_t n = std::min(text.size(), m.text.size());
  std::memcpy(m.text.data(), text.data(), n);
  if (!send_message(m)) {
    return false;
  }
  ++counters_.texts_sent;
  return true;
}

}  // namespace saflip::drivers::mavlink_link
