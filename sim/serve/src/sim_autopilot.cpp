#include "saflip/sim/serve/sim_autopilot.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "saflip/core/frames.hpp"

namespace saflip::sim {
namespace {

namespace mav = drivers::mavlink;

// PX4 px4_custom_mode.h: main mode << 16 | sub mode << 24.
constexpr std::uint32_t kPx4Posctl = 3U << 16U;
constexpr std::uint32_t kPx4Offboard = 6U << 16U;
constexpr std::uint32_t kPx4AutoLoiter = (4U << 16U) | (3U << 24U);
// ardupilotmega.xml COPTER_MODE.
constexpr std::uint32_t kCopterGuided = 4;
constexpr std::uint32_t kCopterLoiter = 5;
// MAV_MODE_FLAG: armed | stabilize | guided | custom (PX4 adds manual input).
constexpr std::uint8_t kPx4BaseArmed = 157;
constexpr std::uint8_t kCopterBaseArmed = 217;
constexpr std::uint8_t kMavStateActive = 4;
constexpr std::uint8_t kMavResultAccepted = 0;
constexpr std::uint8_t kMavResultUnsupported = 3;
constexpr std::uint16_t kPositionBits = 0x7;
constexpr std::uint16_t kYawIgnoreBit = 0x400;
constexpr std::uint8_t kEstimatorVio = 6;  // MAV_ESTIMATOR_TYPE as PX4 reports its EKF

std::int64_t ns_from_s(double s) {
  return static_cast<std::int64_t>(s * 1e9);
}

}  // namespace

SimAutopilot::SimAutopilot(const SimAutopilotConfig& cfg, Multirotor& vehicle, SimAutopilotEvents events)
    : cfg_(cfg),
      vehicle_(vehicle),
      events_(std::move(events)),
      autopilot_writer_(cfg.sysid, cfg.compid),
      camera_writer_(cfg.sysid, cfg.camera_compid) {}

template <typename M>
void SimAutopilot::emit(mav::FrameWriter& w, const M& m) {
  const std::size_t n = w.write(m, buf_);
  if (n > 0 && events_.send) {
    events_.send(std::span<const std::uint8_t>(buf_.data(), n));
  }
}

bool SimAutopilot::companion_in_control() const {
  return armed_ && mode_ == Mode::kCompanion;
}

std::uint32_t SimAutopilot::custom_mode() const {
  const bool px4 = cfg_.kind == AutopilotKind::kPx4;
  switch (mode_) {
    case Mode::kCompanion:
      return px4 ? kPx4Offboard : kCopterGuided;
    case Mode::kAutoHold:
      return px4 ? kPx4AutoLoiter : kCopterLoiter;
    case Mode::kManualHold:
      break;
  }
  return px4 ? kPx4Posctl : kCopterLoiter;
}

const char* SimAutopilot::mode_name() const {
  const bool px4 = cfg_.kind == AutopilotKind::kPx4;
  switch (mode_) {
    case Mode::kCompanion:
      return px4 ? "OFFBOARD" : "GUIDED";
    case Mode::kAutoHold:
      return px4 ? "AUTO_LOITER" : "LOITER";
    case Mode::kManualHold:
      break;
  }
  return px4 ? "POSCTL" : "LOITER";
}

void SimAutopilot::hold_here() {
  vehicle_.set_reference(vehicle_.true_view_pose());
}

void SimAutopilot::set_mode(Mode m, std::int64_t t_ns) {
  if (m == mode_) {
    return;
  }
  mode_ = m;
  ++counters_.mode_changes;
  if (m != Mode::kCompanion) {
    hold_here();
  }
  send_heartbeat(t_ns);  // an autopilot announces a mode change at once
  if (events_.mode) {
    events_.mode(t_ns, mode_name());
  }
}

bool SimAutopilot::engage(std::int64_t t_ns) {
  const bool streaming = have_setpoint_ && t_ns - last_setpoint_ns_ <= ns_from_s(1.0);
  if (!armed_ || (cfg_.kind == AutopilotKind::kPx4 && !streaming)) {
    return false;
  }
  engaged_once_ = true;
  set_mode(Mode::kCompanion, t_ns);
  return true;
}

void SimAutopilot::take_control_back(std::int64_t t_ns) {
  engaged_once_ = true;  // the operator has it now: no automatic hand-over again
  set_mode(Mode::kManualHold, t_ns);
}

void SimAutopilot::send_heartbeat(std::int64_t /*t_ns*/) {
  if (!heartbeat_on_) {
    return;
  }
  const bool px4 = cfg_.kind == AutopilotKind::kPx4;
  mav::Heartbeat hb;
  hb.type = mav::kMavTypeQuadrotor;
  hb.autopilot = px4 ? mav::kMavAutopilotPx4 : mav::kMavAutopilotArduPilotMega;
  hb.base_mode = px4 ? kPx4BaseArmed : kCopterBaseArmed;
  hb.custom_mode = custom_mode();
  hb.system_status = kMavStateActive;
  emit(autopilot_writer_, hb);
  ++counters_.heartbeats_sent;
}

void SimAutopilot::send_pose(std::int64_t t_ns) {
  // The autopilot's estimate (noisy, biased), as its EKF would report it; velocity from the state.
  const core::ViewPose& est = vehicle_.estimate();
  const Eigen::Vector3d p_ned = core::enu_to_ned(est.p_map_m);
  const Eigen::Quaterniond q_ned_frd = core::q_enu_flu_to_q_ned_frd(core::quat_from_yaw(est.yaw_rad));
  const Eigen::Vector3d v_ned = core::enu_to_ned(vehicle_.state().v_map_mps);
  const std::array<float, 4> q = core::quat_to_mavlink(q_ned_frd);
  const auto boot_ms = static_cast<std::uint32_t>((t_ns - t0_ns_) / 1'000'000);
  if (cfg_.kind == AutopilotKind::kPx4) {
    mav::Odometry o;
    o.time_usec = static_cast<std::uint64_t>((t_ns - t0_ns_) / 1000);
    o.x = static_cast<float>(p_ned.x());
    o.y = static_cast<float>(p_ned.y());
    o.z = static_cast<float>(p_ned.z());
    o.q = q;
    const Eigen::Vector3d v_frd = q_ned_frd.inverse() * v_ned;
    o.vx = static_cast<float>(v_frd.x());
    o.vy = static_cast<float>(v_frd.y());
    o.vz = static_cast<float>(v_frd.z());
    o.yawspeed = static_cast<float>(-vehicle_.state().yaw_rate_rps);  // FRD z points down
    o.pose_covariance[0] = std::numeric_limits<float>::quiet_NaN();
    o.velocity_covariance[0] = std::numeric_limits<float>::quiet_NaN();
    o.frame_id = mav::kMavFrameLocalNed;
    o.child_frame_id = mav::kMavFrameBodyFrd;
    o.estimator_type = kEstimatorVio;
    o.quality = 100;
    emit(autopilot_writer_, o);
  } else {
    mav::LocalPositionNed lp;
    lp.time_boot_ms = boot_ms;
    lp.x = static_cast<float>(p_ned.x());
    lp.y = static_cast<float>(p_ned.y());
    lp.z = static_cast<float>(p_ned.z());
    lp.vx = static_cast<float>(v_ned.x());
    lp.vy = static_cast<float>(v_ned.y());
    lp.vz = static_cast<float>(v_ned.z());
    emit(autopilot_writer_, lp);
    mav::AttitudeQuaternion aq;
    aq.time_boot_ms = boot_ms;
    aq.q1 = q[0];
    aq.q2 = q[1];
    aq.q3 = q[2];
    aq.q4 = q[3];
    aq.yawspeed = static_cast<float>(-vehicle_.state().yaw_rate_rps);
    emit(autopilot_writer_, aq);
  }
  ++counters_.poses_sent;
}

void SimAutopilot::tick(std::int64_t t_ns) {
  if (t0_ns_ < 0) {
    t0_ns_ = t_ns;
    next_heartbeat_ns_ = t_ns;
    next_pose_ns_ = t_ns;
  }
  if (cfg_.auto_engage && !engaged_once_ && mode_ == Mode::kManualHold && have_setpoint_ &&
      t_ns - last_setpoint_ns_ <= ns_from_s(cfg_.stream_gap_s) &&
      t_ns - stream_start_ns_ > ns_from_s(cfg_.engage_after_s)) {
    engage(t_ns);
  }
  if (cfg_.kind == AutopilotKind::kPx4 && mode_ == Mode::kCompanion &&
      t_ns - last_setpoint_ns_ > ns_from_s(cfg_.offboard_loss_s)) {
    ++counters_.offboard_losses;
    set_mode(Mode::kAutoHold, t_ns);  // COM_OBL_RC_ACT: hold position
  }
  if (t_ns >= next_heartbeat_ns_) {
    next_heartbeat_ns_ += ns_from_s(1.0 / cfg_.heartbeat_rate_hz);
    send_heartbeat(t_ns);
  }
  if (t_ns >= next_pose_ns_) {
    next_pose_ns_ += ns_from_s(1.0 / cfg_.pose_rate_hz);
    send_pose(t_ns);
  }
}

void SimAutopilot::on_setpoint(const mav::Frame& f, std::int64_t t_ns) {
  mav::SetPositionTargetLocalNed sp;
  (void)mav::decode(f, sp);
  const bool for_us = sp.target_system == 0 || sp.target_system == cfg_.sysid;
  const bool usable = sp.coordinate_frame == mav::kMavFrameLocalNed && (sp.type_mask & kPositionBits) == 0 &&
                      std::isfinite(sp.x) && std::isfinite(sp.y) && std::isfinite(sp.z);
  if (!for_us || !usable) {
    ++counters_.setpoints_ignored;
    return;
  }
  ++counters_.setpoints;
  if (!have_setpoint_ || t_ns - last_setpoint_ns_ > ns_from_s(cfg_.stream_gap_s)) {
    stream_start_ns_ = t_ns;
  }
  have_setpoint_ = true;
  last_setpoint_ns_ = t_ns;
  if (!companion_in_control()) {
    return;  // other modes ignore offboard setpoints
  }
  core::ViewPose ref;
  ref.p_map_m = core::ned_to_enu(Eigen::Vector3d(sp.x, sp.y, sp.z));
  const bool use_yaw = (sp.type_mask & kYawIgnoreBit) == 0 && std::isfinite(sp.yaw);
  ref.yaw_rad = use_yaw ? core::yaw_ned_to_enu(sp.yaw) : vehicle_.reference().yaw_rad;
  vehicle_.set_reference(ref);
}

void SimAutopilot::on_command(const mav::Frame& f, std::int64_t t_ns) {
  mav::CommandLong c;
  (void)mav::decode(f, c);
  if (c.target_system != 0 && c.target_system != cfg_.sysid) {
    ++counters_.unhandled_frames;
    return;
  }
  const bool to_camera = c.target_component == cfg_.camera_compid || c.target_component == 0;
  mav::CommandAck ack;
  ack.command = c.command;
  ack.target_system = f.sysid;
  ack.target_component = f.compid;
  if (c.command == mav::kMavCmdImageStartCapture && to_camera) {
    ++counters_.camera_commands;
    ack.result = kMavResultAccepted;
    emit(camera_writer_, ack);
    mav::CameraTriggerMsg trig;
    trig.time_usec = static_cast<std::uint64_t>((t_ns - t0_ns_) / 1000);
    const float seq = c.param[3];
    trig.seq = std::isfinite(seq) && seq >= 0.0F ? static_cast<std::uint32_t>(std::lround(seq)) : 0U;
    emit(camera_writer_, trig);
    ++counters_.camera_triggers;
    if (events_.capture) {
      events_.capture(t_ns, trig.seq);
    }
    return;
  }
  ++counters_.commands_unsupported;
  ack.result = kMavResultUnsupported;
  emit(to_camera && c.target_component != 0 ? camera_writer_ : autopilot_writer_, ack);
}

void SimAutopilot::handle(const mav::Frame& f, std::int64_t t_ns) {
  if (t0_ns_ < 0) {
    t0_ns_ = t_ns;
  }
  if (f.sysid != cfg_.sysid) {
    ++counters_.foreign_frames;  // a companion shares its autopilot's system id
    return;
  }
  ++counters_.frames;
  switch (f.msgid) {
    case mav::SetPositionTargetLocalNed::kId:
      on_setpoint(f, t_ns);
      break;
    case mav::CommandLong::kId:
      on_command(f, t_ns);
      break;
    case mav::Heartbeat::kId:
      ++counters_.companion_heartbeats;
      last_companion_hb_ns_ = t_ns;
      break;
    case mav::StatusText::kId: {
      mav::StatusText st;
      (void)mav::decode(f, st);
      ++counters_.texts;
      if (events_.text) {
        events_.text(t_ns, st.severity, std::string(st.text.data(), st.text_length()));
      }
      break;
    }
    case mav::Timesync::kId: {
      mav::Timesync ts;
      (void)mav::decode(f, ts);
      if (ts.tc1 == 0) {
        mav::Timesync r;
        r.tc1 = t_ns - t0_ns_;
        r.ts1 = ts.ts1;
        r.target_system = f.sysid;
        r.target_component = f.compid;
        emit(autopilot_writer_, r);
        ++counters_.timesync_answers;
      }
      break;
    }
    default:
      ++counters_.unhandled_frames;
      break;
  }
}

}  // namespace saflip::sim
