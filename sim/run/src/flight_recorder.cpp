#include "saflip/sim/run/flight_recorder.hpp"

#include <filesystem>

namespace saflip::sim {

FlightRecorder::FlightRecorder(const SimMission& m, const RunOptions& options, const SimRig& rig,
                               const WallTimedTask& timer)
    : m_(m),
      options_(options),
      rig_(rig),
      timer_(timer),
      out_dir_(options.out_root + "/" + m.name),
      camera_{m.mission.params.view.hfov_rad, m.mission.params.view.vfov_rad, m.mission.params.view.camera_yaw_rad} {
  path_.push_back(rig.vehicle->state().p_map_m);
}

bool FlightRecorder::open(std::string& error) {
  if (!options_.write_files) {
    return true;
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir_, ec);
  if (ec) {
    error = out_dir_ + ": cannot create the output folder: " + ec.message();
    return false;
  }
  if (!log_.open(out_dir_ + "/flight.mcap", error)) {
    return false;
  }
  std::vector<Eigen::Vector3d> lm;
  for (std::uint32_t i = 0; i < m_.mission.route.count; ++i) {
    lm.push_back(m_.mission.route.waypoints_map_m[i]);
  }
  log_.landmarks(kSimT0Ns, lm);
  return true;
}

bool FlightRecorder::close(std::string& error) {
  return !options_.write_files || log_.close(error);
}

double FlightRecorder::duration_s() const {
  return static_cast<double>(path_.size() - 1) * static_cast<double>(kVehicleStepNs) * 1e-9;
}

void FlightRecorder::after_cycle(std::int64_t /*t_ns*/) {
  drain_telemetry();
  drain_events();
}

void FlightRecorder::drain_telemetry() {
  rt::TelemetryFrame f;
  while (rig_.telemetry->try_pop(f)) {
    if (f.planned) {
      cycle_us_.push_back(timer_.last_us());
      if (options_.write_files) {
        log_.horizon(f.t_ns, std::span(f.horizon.data(), f.horizon_count));
        const hal::LidarScan& scan = rig_.cycle->planned_scan();
        const Eigen::Matrix3f R = rig_.cycle->planned_T_map_sensor().linear().cast<float>();
        const Eigen::Vector3f tr = rig_.cycle->planned_T_map_sensor().translation().cast<float>();
        scan_map_.resize(scan.size());
        for (std::size_t i = 0; i < scan.size(); ++i) {
          scan_map_[i] = R * scan.xyz_m()[i] + tr;
        }
        log_.scan(f.t_ns, scan_map_);
      }
    }
    if (f.has_reference && (!have_reference_ || !f.reference.p_map_m.isApprox(last_reference_.p_map_m, 0.0) ||
                            f.reference.yaw_rad != last_reference_.yaw_rad)) {
      ++reference_id_;
      last_reference_ = f.reference;
      have_reference_ = true;
      if (options_.write_files) {
        log_.reference(f.t_ns, f.reference);
      }
    }
    reference_is_view_pose_ = f.reference_is_view_pose;
    state_ = f.state;
  }
}

void FlightRecorder::drain_events() {
  core::MissionEvent e;
  while (rig_.events->try_pop(e)) {
    const core::MissionState before = events_.empty() ? core::MissionState::kIdle : events_.back().state;
    events_.push_back(e);
    if (e.reason == core::EventReason::kHorizontalSweep) {
      ++sweep_id_;
      vertical_switch_ = false;
    } else if (e.reason == core::EventReason::kVerticalSwitch) {
      vertical_switch_ = true;
    }
    std::string text = std::string(core::to_string(e.reason));
    if (e.veto != core::VetoReason::kNone) {
      text += std::string(" (") + core::to_string(e.veto) + ")";
    }
    if (e.stale != core::StaleSensor::kNone) {
      text += std::string(" (") + core::to_string(e.stale) + ")";
    }
    report_events_.push_back(
        {static_cast<double>(e.t_ns - kSimT0Ns) * 1e-9, std::string(core::to_string(e.state)) + ": " + text});
    if (options_.write_files) {
      log_.event(e.t_ns, core::to_string(before), core::to_string(e.state), text,
                 e.state == core::MissionState::kHold || e.state == core::MissionState::kAbort
                     ? foxglove::LogLevel::kWarning
                     : foxglove::LogLevel::kInfo);
    }
  }
}

bool FlightRecorder::after_step(std::int64_t t_ns) {
  const Multirotor& vehicle = *rig_.vehicle;
  path_.push_back(vehicle.state().p_map_m);
  // An image is a view pose the vehicle really reached; only surface-relative view poses are
  // images (TRANSIT and INSPECT), not the straight legs of a far transit or of the way home. Overlaps pair images of
  // one horizontal sweep (DESIGN 7.1): transit and vertical-switch images belong to none (-1).
  if (have_reference_ && reference_is_view_pose_ &&
      (state_ == core::MissionState::kTransit || state_ == core::MissionState::kInspect)) {
    const int sweep = state_ == core::MissionState::kInspect && !vertical_switch_ ? sweep_id_ : -1;
    if (captures_.update(t_ns, vehicle.true_view_pose(), reference_id_, last_reference_, sweep) &&
        options_.write_files) {
      log_.capture(t_ns, static_cast<std::uint32_t>(captures_.captures().size() - 1), vehicle.true_view_pose(),
                   foxglove::Rgba{0.2, 0.6, 1.0, 1.0});
    }
  }
  if (options_.write_files && t_ns >= next_log_) {
    next_log_ += 100'000'000;
    log_.vehicle_pose(t_ns, vehicle.true_pose());
    log_.pose_estimate(t_ns, vehicle.estimate().to_pose());
  }
  if (t_ns >= next_distance_ && state_ == core::MissionState::kInspect) {
    next_distance_ += 500'000'000;
    const auto d = true_viewing_distance(*rig_.world, camera_, vehicle.true_view_pose(), 150.0);
    if (d) {
      distance_series_.emplace_back(static_cast<double>(t_ns - kSimT0Ns) * 1e-9, *d);
    }
  }
  if (options_.progress && t_ns >= next_progress_) {
    next_progress_ += 1'000'000'000;
    options_.progress(static_cast<double>(t_ns - kSimT0Ns) * 1e-9, state_, rig_.cycle->planner().mission().landmark(),
                      m_.mission.route.count);
  }
  return state_ != core::MissionState::kDone && state_ != core::MissionState::kAbort;
}

}  // namespace saflip::sim
