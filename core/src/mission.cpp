#include "saflip/core/mission.hpp"

#include <algorithm>
#include <cmath>

namespace saflip::core {

const char* to_string(MissionState s) {
  switch (s) {
    case MissionState::kIdle:
      return "IDLE";
    case MissionState::kTransit:
      return "TRANSIT";
    case MissionState::kInspect:
      return "INSPECT";
    case MissionState::kHold:
      return "HOLD";
    case MissionState::kReturn:
      return "RETURN";
    case MissionState::kDone:
      return "DONE";
    case MissionState::kAbort:
      return "ABORT";
  }
  return "UNKNOWN";
}

const char* to_string(EventReason r) {
  switch (r) {
    case EventReason::kStarted:
      return "started";
    case EventReason::kFirstLandmarkReached:
      return "first landmark reached";
    case EventReason::kLandmarkReached:
      return "landmark reached";
    case EventReason::kVerticalSwitch:
      return "vertical overlap switch";
    case EventReason::kHorizontalSweep:
      return "horizontal sweep";
    case EventReason::kAllLandmarksReached:
      return "all landmarks reached";
    case EventReason::kReturnApproach:
      return "return: direct approach to start";
    case EventReason::kReturnComplete:
      return "returned to start";
    case EventReason::kNoSurface:
      return "no surface of interest";
    case EventReason::kSafetyVeto:
      return "safety veto";
    case EventReason::kStaleSensor:
      return "stale sensor";
    case EventReason::kResumed:
      return "resumed";
    case EventReason::kHoldTimeout:
      return "hold timeout";
    case EventReason::kNoSurfaceReturn:
      return "no surface: return";
    case EventReason::kReturnBlocked:
      return "return blocked";
    case EventReason::kOperatorAbort:
      return "operator abort";
    case EventReason::kCommandedReturn:
      return "commanded return";
  }
  return "unknown";
}

bool Mission::init(const MissionRoute& route, const PlannerParams& params) {
  route_ = route;
  params_ = params;
  ready_ = route.count > 0 && route.count <= MissionRoute::kMaxWaypoints && check(params) == ParamsCheck::kOk;
  for (std::uint32_t i = 0; ready_ && i < route.count; ++i) {
    ready_ = route.waypoints_map_m[i].allFinite();
  }
  reset();
  return ready_;
}

void Mission::reset() {
  state_ = MissionState::kIdle;
  resume_state_ = MissionState::kIdle;
  hold_cause_ = EventReason::kNoSurface;
  hold_since_ns_ = 0;
  landmark_ = 0;
  return_direct_ = false;
  sweep_ = Sweep::kNone;
  directions_ = Signs{0, 0};
  sweep_h_ = 0;
  horizon_.size = 0;
  out_.state = MissionState::kIdle;
  out_.has_reference = false;
  out_.reference_count = 0;
  out_.verdict = SafetyVerdict{};
  out_.stale = StaleSensor::kNone;
  out_.surface = StepStatus::kOk;
  out_.landmark = 0;
}

bool Mission::start(std::int64_t t_ns, const ViewPose& vehicle) {
  if (!ready_ || state_ != MissionState::kIdle) {
    return false;
  }
  start_ = vehicle;
  landmark_ = 0;
  new_target();
  transition(MissionState::kTransit, EventReason::kStarted, t_ns);
  return true;
}

void Mission::abort(std::int64_t t_ns) {
  if (state_ == MissionState::kDone || state_ == MissionState::kAbort) {
    return;
  }
  transition(MissionState::kAbort, EventReason::kOperatorAbort, t_ns);
  out_.has_reference = false;
  out_.reference_count = 0;
}

bool Mission::command_return(std::int64_t t_ns) {
  const bool flying = state_ == MissionState::kTransit || state_ == MissionState::kInspect ||
                      (state_ == MissionState::kHold && resume_state_ != MissionState::kReturn);
  if (!flying) {
    return false;
  }
  return_direct_ = false;
  new_target();
  transition(MissionState::kReturn, EventReason::kCommandedReturn, t_ns);
  return true;
}

void Mission::shift_clock(std::int64_t dt_ns) {
  hold_since_ns_ += dt_ns;
}

void Mission::emit(EventReason reason, std::int64_t t_ns) {
  MissionEvent e;
  e.state = state_;
  e.reason = reason;
  e.t_ns = t_ns;
  e.landmark = landmark_;
  if (reason == EventReason::kSafetyVeto) {
    e.veto = out_.verdict.reason;
  }
  if (reason == EventReason::kStaleSensor) {
    e.stale = out_.stale;
  }
  events_.push(e);
}

void Mission::transition(MissionState to, EventReason reason, std::int64_t t_ns) {
  state_ = to;
  emit(reason, t_ns);
}

void Mission::hold_here(const ViewPose& pose) {
  const std::uint32_t n = std::min(params_.view.horizon, kMaxHorizon);
  for (std::uint32_t k = 0; k < n; ++k) {
    out_.references[k] = pose;
  }
  out_.reference_count = n;
  out_.reference = pose;
  out_.has_reference = true;
}

void Mission::enter_hold(const MissionInput& in, EventReason reason) {
  resume_state_ = state_;
  hold_cause_ = reason;
  hold_since_ns_ = in.t_ns;
  hold_pose_ = in.vehicle;
  transition(MissionState::kHold, reason, in.t_ns);
  hold_here(hold_pose_);
}

void Mission::note_sweep(const Signs& s, std::int64_t t_ns) {
  Sweep now = sweep_;
  if (s.h != 0) {
    now = Sweep::kHorizontal;
  } else if (s.v != 0) {
    now = Sweep::kVertical;
  }
  if (sweep_ == Sweep::kHorizontal && now == Sweep::kVertical) {
    emit(EventReason::kVerticalSwitch, t_ns);
  } else if (sweep_ == Sweep::kVertical && now == Sweep::kHorizontal) {
    emit(EventReason::kHorizontalSweep, t_ns);
  }
  sweep_ = now;
}

void Mission::plan_straight(const ViewPose& from, const Eigen::Vector3d& target, double yaw_rad) {
  const std::uint32_t n = std::min(params_.view.horizon, kMaxHorizon);
  // Half of step_max per step: well inside the limit safety enforces, whatever the rounding.
  const double step_m = 0.5 * params_.safety.step_max_m;
  Eigen::Vector3d p = from.p_map_m;
  for (std::uint32_t k = 0; k < n; ++k) {
    const Eigen::Vector3d to_go = target - p;
    const double remaining = to_go.norm();
    if (remaining > step_m) {
      p += to_go * (step_m / remaining);
    } else {
      p = target;
    }
    out_.references[k] = ViewPose{p, yaw_rad};
  }
  out_.reference_count = n;
  horizon_.size = 0;
}

SignRule Mission::rule_toward(const Eigen::Vector3d& target_map_m) const {
  SignRule rule = SignRule::toward(target_map_m, params_.mission.locality_radius_m);
  rule.vertical_phase = sweep_ == Sweep::kVertical;
  rule.h_direction = directions_.h;
  rule.v_direction = directions_.v;
  rule.sweep_h = sweep_h_;
  return rule;
}

void Mission::publish_horizon(std::int64_t t_ns) {
  const Signs& taken = horizon_.steps[0].decision.signs;
  note_sweep(taken, t_ns);
  if (taken.h != 0) {
    directions_.h = taken.h;
    sweep_h_ = taken.h;
  } else if (taken.v != 0) {
    directions_.v = taken.v;
  }
  for (std::uint32_t k = 0; k < horizon_.size; ++k) {
    out_.references[k] = horizon_.steps[k].ref;
  }
  out_.reference_count = horizon_.size;
}

Mission::Attempt Mission::plan_toward_landmark(const MissionInput& in, const NearestSource& surface) {
  SignRule rule;
  // The first step is also the horizon's first: it is planned once and the horizon extended.
  ViewStep& first = horizon_.steps[0];
  // Each pass either breaks or advances the landmark, so the loop ends within count + 1 passes.
  for (std::uint32_t pass = 0; pass <= route_.count; ++pass) {
    rule = rule_toward(route_.waypoints_map_m[landmark_]);
    rule.max_landmark_depth_m = params_.view.d_view_m;
    first = view_step(surface, in.vehicle, nullptr, rule, params_.view);
    out_.surface = first.status;
    if (first.status != StepStatus::kOk) {
      horizon_.size = 0;
      return Attempt{false, EventReason::kNoSurface};
    }
    if (!first.decision.reached) {
      break;
    }
    ++landmark_;
    new_target();
    if (state_ == MissionState::kTransit) {
      transition(MissionState::kInspect, EventReason::kFirstLandmarkReached, in.t_ns);
    } else {
      emit(EventReason::kLandmarkReached, in.t_ns);
    }
    if (landmark_ >= route_.count) {
      landmark_ = route_.count - 1;
      return_direct_ = false;
      new_target();
      transition(MissionState::kReturn, EventReason::kAllLandmarksReached, in.t_ns);
      return Attempt{true, EventReason::kNoSurface};
    }
  }
  horizon_.size = 1;
  horizon_.status = StepStatus::kOk;
  extend_horizon(surface, rule, params_.view, horizon_);
  publish_horizon(in.t_ns);
  return Attempt{true, EventReason::kNoSurface};
}

Mission::Attempt Mission::plan_return(const MissionInput& in, const NearestSource& surface) {
  const Eigen::Vector3d& home = start_.p_map_m;
  if ((in.vehicle.p_map_m - home).norm() <= params_.mission.return_tolerance_m) {
    hold_pose_ = in.vehicle;
    transition(MissionState::kDone, EventReason::kReturnComplete, in.t_ns);
    hold_here(hold_pose_);
    return Attempt{true, EventReason::kNoSurface};
  }
  if (!return_direct_) {
    const SignRule rule = rule_toward(home);
    ViewStep& first = horizon_.steps[0];
    first = view_step(surface, in.vehicle, nullptr, rule, params_.view);
    out_.surface = first.status;
    if (first.status == StepStatus::kOk && !first.decision.reached) {
      horizon_.size = 1;
      horizon_.status = StepStatus::kOk;
      extend_horizon(surface, rule, params_.view, horizon_);
      publish_horizon(in.t_ns);
      return Attempt{true, EventReason::kNoSurface};
    }
    if (first.status == StepStatus::kOk) {
      return_direct_ = true;
      emit(EventReason::kReturnApproach, in.t_ns);
    }
  }
  plan_straight(in.vehicle, home, start_.yaw_rad);
  return Attempt{true, EventReason::kNoSurface};
}

Mission::Attempt Mission::plan_active(const MissionInput& in, const NearestSource& surface,
                                      const NearestSource& all_points) {
  Attempt a;
  if (state_ == MissionState::kTransit || state_ == MissionState::kInspect) {
    a = plan_toward_landmark(in, surface);
    if (!a.ok) {
      return a;
    }
  }
  if (state_ == MissionState::kReturn) {
    a = plan_return(in, surface);
  }
  if (state_ == MissionState::kDone) {
    return Attempt{true, EventReason::kNoSurface};
  }
  out_.verdict = check_horizon(out_.accepted(), in.vehicle, all_points, params_.safety);
  if (!out_.verdict.accepted()) {
    return Attempt{false, EventReason::kSafetyVeto};
  }
  out_.has_reference = true;
  out_.reference = out_.references[0];
  return Attempt{true, EventReason::kNoSurface};
}

const MissionOutput& Mission::update(const MissionInput& in, const NearestSource& surface,
                                     const NearestSource& all_points) {
  out_.stale = check_staleness(in.t_ns, in.sensors, params_.safety);
  out_.verdict = SafetyVerdict{};
  out_.surface = StepStatus::kOk;
  switch (state_) {
    case MissionState::kIdle:
    case MissionState::kAbort:
      out_.has_reference = false;
      out_.reference_count = 0;
      break;
    case MissionState::kDone:
      hold_here(hold_pose_);
      break;
    case MissionState::kHold: {
      hold_here(hold_pose_);
      const bool timed_out = in.t_ns - hold_since_ns_ >= params_.safety.hold_timeout_ns;
      const bool give_up_now =
          hold_cause_ == EventReason::kNoSurface && params_.mission.on_no_surface == NoSurfaceAction::kReturn;
      if ((timed_out || give_up_now) && resume_state_ == MissionState::kReturn) {
        if (timed_out) {
          transition(MissionState::kAbort, EventReason::kReturnBlocked, in.t_ns);
          out_.has_reference = false;
          out_.reference_count = 0;
          break;
        }
      } else if (timed_out || give_up_now) {
        return_direct_ = false;
        new_target();
        transition(MissionState::kReturn, timed_out ? EventReason::kHoldTimeout : EventReason::kNoSurfaceReturn,
                   in.t_ns);
        const Attempt a = plan_active(in, surface, all_points);
        if (!a.ok) {
          enter_hold(in, a.hold_reason);
        }
        break;
      }
      if (out_.stale != StaleSensor::kNone && resume_state_ != MissionState::kReturn) {
        break;  // still stale: keep holding
      }
      // Probe: would the interrupted state fly now?
      state_ = resume_state_;
      const Attempt a = plan_active(in, surface, all_points);
      if (a.ok) {
        emit(EventReason::kResumed, in.t_ns);
      } else {
        resume_state_ = state_;  // the probe may have advanced (e.g. INSPECT -> RETURN)
        hold_cause_ = a.hold_reason;
        state_ = MissionState::kHold;
        hold_here(hold_pose_);
      }
      break;
    }
    case MissionState::kTransit:
    case MissionState::kInspect:
    case MissionState::kReturn: {
      if (out_.stale != StaleSensor::kNone && state_ != MissionState::kReturn) {
        enter_hold(in, EventReason::kStaleSensor);
        break;
      }
      const Attempt a = plan_active(in, surface, all_points);
      if (!a.ok) {
        enter_hold(in, a.hold_reason);
      }
      break;
    }
  }
  out_.state = state_;
  out_.landmark = landmark_;
  return out_;
}

}  // namespace saflip::core
