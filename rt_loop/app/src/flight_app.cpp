#include "saflip/rt/flight_app.hpp"

namespace saflip::rt {
namespace {

using core::MissionState;
using hal::TextSeverity;

bool flying(MissionState s) {
  return s == MissionState::kTransit || s == MissionState::kInspect || s == MissionState::kReturn ||
         s == MissionState::kHold;
}

TextLine saflip_line() {
  TextLine l;
  l.add("saflip: ");
  return l;
}

}  // namespace

bool FlightApp::init(const AppConfig& cfg, const AppIo& io) {
  if (io.cycle == nullptr || io.autopilot == nullptr || io.camera == nullptr || io.text == nullptr ||
      io.driver == nullptr) {
    return false;
  }
  cfg_ = cfg;
  io_ = io;
  texts_ = OperatorTexts(cfg.text_limits);
  // Nothing flies before the autopilot has said it hands control over.
  io_.cycle->pause(0);
  ready_ = true;
  return true;
}

void FlightApp::gate(std::int64_t now_ns, const hal::AutopilotStatus& status) {
  FlightCycle& cycle = *io_.cycle;
  const bool fresh = status.heard && now_ns - status.last_heartbeat_t_ns <= cfg_.heartbeat_timeout_ns;
  if (status.heard && !heard_) {
    heard_ = true;
    say(TextSeverity::kInfo, saflip_line().add("autopilot heard, waiting for control"));
  }
  if (!fresh) {
    in_control_ = false;
    if (!heard_) {
      return;  // never heard: stays paused from init()
    }
    if (!link_lost_) {
      link_lost_ = true;
      lost_since_ns_ = now_ns;
      ++counters_.link_losses;
      cycle.pause(now_ns);
      say(TextSeverity::kCritical, saflip_line().add("autopilot heartbeat lost: HOLD"));
    }
    const std::int64_t hold_ns = cycle.planner().params().safety.hold_timeout_ns;
    if (cfg_.link_lost_action == LinkLostAction::kReturn && !returning_on_loss_ && now_ns - lost_since_ns_ >= hold_ns &&
        flying(cycle.state())) {
      cycle.resume(now_ns);
      if (cycle.command_return(now_ns)) {
        returning_on_loss_ = true;
        ++counters_.link_returns;
        say(TextSeverity::kCritical, saflip_line().add("autopilot lost: RETURN"));
      } else {
        cycle.pause(now_ns);  // nothing to return from: keep holding
      }
    }
    return;
  }
  if (link_lost_) {
    link_lost_ = false;
    say(TextSeverity::kWarning, saflip_line().add("autopilot heartbeat back"));
  }
  returning_on_loss_ = false;
  const bool control = status.armed && status.companion_mode;
  if (control && !in_control_) {
    in_control_ = true;
    cycle.resume(now_ns);
    ++counters_.resumes;
    say(TextSeverity::kInfo, saflip_line().add("in control: mission runs"));
  } else if (!control && (in_control_ || !cycle.paused())) {
    in_control_ = false;
    cycle.pause(now_ns);
    ++counters_.pauses;
    say(TextSeverity::kInfo, saflip_line().add(status.armed ? "not in offboard/guided: paused" : "disarmed: paused"));
  }
}

void FlightApp::note_events(MissionState state_before) {
  (void)state_before;
  for (const core::MissionEvent& e : io_.cycle->cycle_events()) {
    if (e.reason == core::EventReason::kHorizontalSweep) {
      ++sweep_;
      vertical_switch_ = false;
    } else if (e.reason == core::EventReason::kVerticalSwitch) {
      vertical_switch_ = true;
    }
    TextLine line = saflip_line();
    line.add(core::to_string(e.state)).add(": ").add(core::to_string(e.reason));
    TextSeverity severity = TextSeverity::kInfo;
    if (e.reason == core::EventReason::kLandmarkReached || e.reason == core::EventReason::kFirstLandmarkReached) {
      line.add(" ").add(static_cast<std::uint64_t>(e.landmark));
    }
    if (e.veto != core::VetoReason::kNone) {
      line.add(" (").add(core::to_string(e.veto)).add(")");
    }
    if (e.stale != core::StaleSensor::kNone) {
      line.add(" (").add(core::to_string(e.stale)).add(")");
    }
    if (e.state == MissionState::kHold) {
      severity = TextSeverity::kWarning;
    }
    if (e.state == MissionState::kAbort || e.reason == core::EventReason::kHoldTimeout ||
        e.reason == core::EventReason::kReturnBlocked) {
      severity = TextSeverity::kCritical;
    }
    say(severity, line);
  }
}

void FlightApp::capture(std::int64_t now_ns, MissionState state_before) {
  const TelemetryFrame& f = io_.cycle->last_frame();
  if (!f.reached || (state_before != MissionState::kTransit && state_before != MissionState::kInspect)) {
    return;
  }
  CaptureEntry entry;
  entry.kind = CaptureEntry::Kind::kRequest;
  hal::CaptureRequest& r = entry.request;
  r.sequence = next_capture_++;
  r.t_ns = now_ns;
  const hal::PoseEstimate& pe = io_.cycle->pose();
  r.pose = core::ViewPose{pe.pose.p_map_m, pe.pose.yaw_rad()};
  r.landmark = f.landmark;
  r.sweep = state_before == MissionState::kInspect && !vertical_switch_ ? sweep_ : -1;
  entry.sent = io_.camera->trigger(r);
  ++counters_.captures;
  if (!entry.sent) {
    ++counters_.capture_send_failures;
  }
  if (io_.captures != nullptr) {
    io_.captures->try_push(entry);
  }
}

CompanionState FlightApp::derive_state() const {
  const MissionState s = io_.cycle->state();
  if (link_lost_ || s == MissionState::kHold || s == MissionState::kAbort) {
    return heard_ ? CompanionState::kCritical : CompanionState::kStandby;
  }
  if (in_control_ && flying(s)) {
    return CompanionState::kActive;
  }
  return CompanionState::kStandby;
}

void FlightApp::run_cycle(std::int64_t now_ns) {
  if (!ready_) {
    return;
  }
  ++counters_.cycles;
  io_.driver->poll(now_ns);
  gate(now_ns, io_.autopilot->status());

  FlightCycle& cycle = *io_.cycle;
  const MissionState before = cycle.state();
  cycle.step(now_ns);
  note_events(before);
  capture(now_ns, before);

  CameraEvent ce;
  while (io_.driver->pop_camera_event(ce)) {
    ++counters_.camera_events;
    if (io_.captures != nullptr) {
      CaptureEntry entry;
      entry.kind = CaptureEntry::Kind::kCamera;
      entry.camera = ce;
      io_.captures->try_push(entry);
    }
  }

  const MissionState s = cycle.state();
  if ((s == MissionState::kDone || s == MissionState::kAbort) && !in_control_ && !finished_) {
    finished_ = true;
    say(TextSeverity::kInfo, saflip_line().add("mission ended: ").add(core::to_string(s)));
    if (io_.executive != nullptr) {
      io_.executive->request_stop();
    }
  }

  texts_.service(now_ns, *io_.text);
  state_ = derive_state();
  io_.driver->service(now_ns, state_);
}

void FlightApp::stop_with_hold(std::int64_t now_ns) {
  if (!ready_) {
    return;
  }
  io_.driver->poll(now_ns);
  io_.cycle->pause(now_ns);
  io_.cycle->step(now_ns);
  // The last word goes out at once, past the rate limit: the program is about to end.
  io_.text->send_text(TextSeverity::kWarning, saflip_line().add("stopping: HOLD").view());
  io_.driver->service(now_ns, CompanionState::kStandby);
}

}  // namespace saflip::rt
