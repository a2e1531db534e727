#include "saflip/rt/flight_cycle.hpp"

#include <cmath>
#include <limits>
#include <utility>

namespace saflip::rt {
namespace {

// A sensor that never delivered is stale from the start.
constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::min() / 4;

bool is_flying(core::MissionState s) {
  return s == core::MissionState::kTransit || s == core::MissionState::kInspect || s == core::MissionState::kReturn ||
         s == core::MissionState::kHold;
}

}  // namespace

bool FlightCycle::init(const CycleConfig& cfg, const core::PlannerParams& params, const core::MissionRoute& route,
                       const CycleIo& io) {
  if (io.lidar == nullptr || io.imu == nullptr || io.pose == nullptr || io.reference == nullptr) {
    return false;
  }
  cfg_ = cfg;
  io_ = io;
  const std::uint32_t rings = io.lidar->rings();
  const std::uint32_t columns = io.lidar->max_columns();
  if (rings == 0 || columns == 0 || !scans_[0].init(rings, columns) || !scans_[1].init(rings, columns)) {
    return false;
  }
  deskew_on_ = params.filter.deskew && cfg.imu_required;
  if (deskew_on_ && !deskew_.init(core::DeskewParams{}, cfg.T_base_sensor)) {
    return false;
  }
  scan_motion_valid_ = false;
  scans_not_deskewed_ = 0;
  planner_ = std::make_unique<core::Planner>();
  if (!planner_->init(params, route, rings * columns, rings)) {
    return false;
  }
  times_ = {kNever, kNever, kNever};
  have_pose_ = have_scan_ = scan_pending_ = has_reference_ = false;
  reference_is_view_ = reference_is_image_ = need_plan_ = paused_ = false;
  pose_resets_ = 0;
  cycle_ = 0;
  reference_send_failures_ = 0;
  return true;
}

bool FlightCycle::start(std::int64_t now_ns) {
  if (!have_pose_) {
    return false;
  }
  const core::ViewPose vehicle{pose_.pose.p_map_m, pose_.pose.yaw_rad()};
  const bool ok = planner_->mission().start(now_ns, vehicle);
  flush_command_events();
  return ok;
}

void FlightCycle::abort(std::int64_t now_ns) {
  planner_->mission().abort(now_ns);
  flush_command_events();
}

void FlightCycle::flush_command_events() {
  // A command between steps: its event goes to the ring now, since step() clears the buffer first.
  drain_events();
  planner_->mission().events().clear();
}

bool FlightCycle::command_return(std::int64_t now_ns) {
  if (!planner_->mission().command_return(now_ns)) {
    return false;
  }
  flush_command_events();
  hold_at_vehicle();
  return true;
}

void FlightCycle::pause(std::int64_t now_ns) {
  if (paused_) {
    return;
  }
  paused_ = true;
  paused_since_ns_ = now_ns;
  hold_at_vehicle();
}

void FlightCycle::resume(std::int64_t now_ns) {
  if (!paused_) {
    return;
  }
  paused_ = false;
  planner_->mission().shift_clock(now_ns - paused_since_ns_);
  hold_at_vehicle();
}

void FlightCycle::hold_at_vehicle() {
  // Until the next plan: hover where the vehicle is now, and plan on the next scan.
  need_plan_ = true;
  if (have_pose_) {
    has_reference_ = true;
    reference_is_view_ = false;
    reference_ = core::ViewPose{pose_.pose.p_map_m, pose_.pose.yaw_rad()};
  }
}

void FlightCycle::plan_on_scan(const core::MissionInput& in) {
  std::swap(incoming_, planned_);
  T_map_sensor_planned_ = T_map_sensor_scan_;
  hal::LidarScan& scan = scans_[planned_];
  if (deskew_on_) {
    // Before scan processing: to the time of the pose T_map_sensor_planned_ was made with.
    const hal::LidarScan::RawPoints raw = scan.raw_points();
    const core::DeskewPoints points{std::span(raw.xyz_m, scan.size()), scan.t_offset_ns(), scan.valid(),
                                    scan.meta.t_ns};
    if (!scan_motion_valid_ || deskew_.deskew(points, scan_motion_) != core::DeskewResult::kDeskewed) {
      ++scans_not_deskewed_;
    }
  }
  core::ScanView view;
  view.points_sensor = scan.xyz_m();
  view.rings = scan.rings();
  view.columns = scan.columns();
  view.T_map_sensor = T_map_sensor_planned_;
  const core::MissionOutput& out = planner_->cycle(view, in);
  scan_pending_ = false;
  need_plan_ = false;
  frame_.planned = true;
  publish(in.t_ns, out);
}

void FlightCycle::update_on_last_scan(const core::MissionInput& in) {
  // The planner's indexes still describe its last scan: the mission can hold, resume or time
  // out on them without waiting for the next one.
  const core::OrganisedSource surface(planner_->surface_index(), planner_->scan().surface_map());
  const core::OrganisedSource all_sensor(planner_->all_index(), scans_[planned_].xyz_m());
  const core::SensorFrameSource all(all_sensor, T_map_sensor_planned_);
  publish(in.t_ns, planner_->mission().update(in, surface, all));
}

void FlightCycle::publish(std::int64_t now_ns, const core::MissionOutput& out) {
  const bool new_reference =
      out.has_reference && (!has_reference_ || !out.reference.p_map_m.isApprox(reference_.p_map_m, 0.0) ||
                            out.reference.yaw_rad != reference_.yaw_rad);
  if (!out.has_reference && need_plan_ && has_reference_) {
    // Mission without a reference of its own yet (e.g. RETURN just commanded, its first plan still
    // to come): keep the cycle's own hold.
  } else {
    has_reference_ = out.has_reference;
  }
  if (out.has_reference) {
    reference_is_view_ = true;
    reference_is_image_ = out.view_poses;
    reference_ = out.reference;
    if (new_reference) {
      reference_t_ns_ = now_ns;
    }
  }
  frame_.horizon_count = out.reference_count;
  for (std::uint32_t i = 0; i < out.reference_count && i < frame_.horizon.size(); ++i) {
    frame_.horizon[i] = out.references[i];
  }
  frame_.verdict = out.verdict;
  frame_.surface = out.surface;
}

void FlightCycle::drain_events() {
  // The buffer is cleared at the start of the next step, so cycle_events() can read it until then.
  if (io_.events != nullptr) {
    for (const core::MissionEvent& e : planner_->mission().events().events()) {
      io_.events->try_push(e);
    }
  }
}

void FlightCycle::step(std::int64_t now_ns) {
  ++cycle_;
  const core::SafetyParams& safety = planner_->params().safety;
  frame_.planned = false;
  frame_.reached = false;
  frame_.pose_reset = false;
  planner_->mission().events().clear();

  // Sensors: everything that arrived since the last cycle.
  const std::size_t n_imu = io_.imu->poll(now_ns, imu_batch_);
  if (n_imu > 0) {
    times_.imu_t_ns = imu_batch_[n_imu - 1].t_ns;
  }
  if (deskew_on_) {
    for (std::size_t i = 0; i < n_imu; ++i) {
      (void)deskew_.add_rate(imu_batch_[i].t_ns, imu_batch_[i].omega_flu_rad_s);  // refusals are counted
    }
  }
  if (!cfg_.imu_required) {
    times_.imu_t_ns = now_ns;
  }
  hal::PoseEstimate pe;
  if (io_.pose->latest(pe) && pe.valid) {
    const bool reset = have_pose_ && pe.reset_epoch != pose_.reset_epoch;
    pose_ = pe;
    have_pose_ = true;
    times_.pose_t_ns = pe.t_ns;
    if (reset) {
      // The estimator jumped: what was planned or placed with the old estimate is not sent.
      ++pose_resets_;
      frame_.pose_reset = true;
      scan_pending_ = false;
      if (has_reference_) {
        hold_at_vehicle();
      }
    }
  }
  hal::LidarScan& incoming = scans_[incoming_];
  if (io_.lidar->poll(incoming) == hal::LidarPoll::kScan && incoming.size() > 0) {
    have_scan_ = true;
    scan_pending_ = true;
    times_.lidar_t_ns = incoming.meta.t_ns;
    // The scan is placed with the pose at its arrival, and deskewed to that pose's time when it
    // is planned on (without deskew the motion during the sweep is left in the points).
    T_map_sensor_scan_ = pose_.pose.transform() * cfg_.T_base_sensor;
    scan_motion_valid_ = have_pose_;
    scan_motion_ = core::DeskewMotion{pose_.t_ns, pose_.pose.q_map_base, pose_.v_map_m_s};
  }

  if (have_pose_ && paused_) {
    // Paused: hover wherever the vehicle is now (the autopilot may have been flown elsewhere).
    reference_ = core::ViewPose{pose_.pose.p_map_m, pose_.pose.yaw_rad()};
    has_reference_ = true;
    reference_is_view_ = false;
    need_plan_ = true;
    frame_.vehicle = reference_;
  } else if (have_pose_) {
    const core::ViewPose vehicle{pose_.pose.p_map_m, pose_.pose.yaw_rad()};
    const core::MissionInput in{now_ns, vehicle, times_};
    core::Mission& mission = planner_->mission();
    if (mission.state() == core::MissionState::kIdle && cfg_.auto_start && have_scan_) {
      mission.start(now_ns, vehicle);
    }
    if (has_reference_ && reference_is_view_) {
      const double dist_m = (vehicle.p_map_m - reference_.p_map_m).norm();
      const double dyaw_rad = std::abs(core::wrap_pi(vehicle.yaw_rad - reference_.yaw_rad));
      if (dist_m <= cfg_.reach_position_m && dyaw_rad <= cfg_.reach_yaw_rad &&
          mission.state() != core::MissionState::kHold) {
        frame_.reached = true;
        frame_.reached_pose = reference_;
      }
    }
    const core::MissionState state = mission.state();
    const bool stale = core::check_staleness(now_ns, times_, safety) != core::StaleSensor::kNone;
    const bool timed_out = has_reference_ && now_ns - reference_t_ns_ > cfg_.replan_timeout_ns;
    if (is_flying(state)) {
      const bool want_plan =
          !has_reference_ || need_plan_ || frame_.reached || timed_out || state == core::MissionState::kHold;
      if (scan_pending_ && want_plan && !stale) {
        plan_on_scan(in);
      } else if (stale || state == core::MissionState::kHold) {
        update_on_last_scan(in);
      }
    }
    frame_.vehicle = vehicle;
  }

  // Reference out: every cycle, so the autopilot's offboard stream never lapses.
  const core::MissionState state = planner_->mission().state();
  if (has_reference_) {
    const bool hold = !reference_is_view_ || state == core::MissionState::kHold || state == core::MissionState::kDone ||
                      state == core::MissionState::kAbort;
    if (!io_.reference->send(hal::Reference{now_ns, reference_, hold})) {
      ++reference_send_failures_;
    }
  }

  // Health and telemetry.
  Health& h = frame_.health;
  h.stale = core::check_staleness(now_ns, times_, safety);
  const hal::ImuStatus imu = io_.imu->status(now_ns);
  h.imu = imu.health;
  h.imu_samples = imu.samples;
  h.imu_dropped = imu.dropped;
  const hal::LidarCounters& lc = io_.lidar->counters();
  h.lidar_scans = lc.scans_complete;
  h.lidar_partial_scans = lc.scans_partial;
  h.lidar_dropped_packets = 0;
  for (const std::uint64_t d : lc.drops) {
    h.lidar_dropped_packets += d;
  }
  h.planner_refused_scans = planner_->refused_scans();
  h.reference_send_failures = reference_send_failures_;
  h.telemetry_dropped = io_.telemetry != nullptr ? io_.telemetry->dropped() : 0;
  h.pose_resets = pose_resets_;
  h.deskew_on = deskew_on_;
  h.deskew = deskew_.counters();
  h.scans_not_deskewed = scans_not_deskewed_;

  frame_.t_ns = now_ns;
  frame_.cycle = cycle_;
  frame_.state = state;
  frame_.landmark = planner_->mission().landmark();
  frame_.have_pose = have_pose_;
  frame_.has_reference = has_reference_;
  frame_.reference = reference_;
  frame_.reference_is_view_pose = has_reference_ && reference_is_view_ && reference_is_image_;
  frame_.scan_sequence = scans_[planned_].meta.sequence;
  frame_.paused = paused_;
  if (io_.telemetry != nullptr) {
    io_.telemetry->try_push(frame_);
  }
  drain_events();
}

}  // namespace saflip::rt
