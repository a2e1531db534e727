#pragma once
// What `saflip sim run` records of a flight, step by step (the SimClock's observer): it drains
// the flight software's telemetry and event rings after each cycle (references, horizons, scans,
// mission events into the MCAP log and the report's event list), and after every dynamics step
// records the true path, detects captures (DESIGN 7.1), samples the true viewing distance, logs
// the poses and reports progress. Scoring reads its records afterwards (mission_outcome.hpp).
//
// Host code, one thread: allocates for its records.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "saflip/core/mission_events.hpp"
#include "saflip/rt/log/flight_log.hpp"
#include "saflip/sim/report/report.hpp"
#include "saflip/sim/run/sim_clock.hpp"
#include "saflip/sim/run/sim_runner.hpp"
#include "saflip/sim/run/wall_timed_task.hpp"
#include "saflip/sim/scoring/captures.hpp"
#include "saflip/sim/scoring/ground_truth.hpp"

namespace saflip::sim {

using rt::log::FlightLog;
namespace foxglove = rt::log::foxglove;

class FlightRecorder final : public SimObserver {
 public:
  FlightRecorder(const SimMission& m, const RunOptions& options, const SimRig& rig, const WallTimedTask& timer);

  /// Creates the output folder and opens the flight log (when options.write_files). False with
  /// `error` naming the path.
  bool open(std::string& error);
  void after_cycle(std::int64_t t_ns) override;
  bool after_step(std::int64_t t_ns) override;
  /// Closes the log. False with `error` when it cannot be written.
  bool close(std::string& error);

  [[nodiscard]] const std::string& out_dir() const { return out_dir_; }
  [[nodiscard]] const CameraModel& camera() const { return camera_; }
  [[nodiscard]] core::MissionState state() const { return state_; }
  [[nodiscard]] const std::vector<Eigen::Vector3d>& path() const { return path_; }
  [[nodiscard]] const std::vector<Capture>& captures() const { return captures_.captures(); }
  [[nodiscard]] const std::vector<double>& planned_cycle_us() const { return cycle_us_; }
  [[nodiscard]] const std::vector<Eigen::Vector2d>& distance_series() const { return distance_series_; }
  [[nodiscard]] const std::vector<ReportEvent>& report_events() const { return report_events_; }
  [[nodiscard]] const std::vector<core::MissionEvent>& events() const { return events_; }
  /// Simulated flight time so far (the dynamics steps recorded).
  [[nodiscard]] double duration_s() const;

 private:
  void drain_telemetry();
  void drain_events();

  const SimMission& m_;
  const RunOptions& options_;
  const SimRig& rig_;
  const WallTimedTask& timer_;
  std::string out_dir_;
  CameraModel camera_;
  FlightLog log_;
  CaptureDetector captures_;
  std::vector<Eigen::Vector3d> path_;
  std::vector<double> cycle_us_;
  std::vector<Eigen::Vector3f> scan_map_;
  std::vector<Eigen::Vector2d> distance_series_;
  std::vector<ReportEvent> report_events_;
  std::vector<core::MissionEvent> events_;
  std::uint32_t reference_id_ = 0;
  core::ViewPose last_reference_{};
  bool have_reference_ = false;
  bool reference_is_view_pose_ = false;  // the last reference is an image's view pose
  int sweep_id_ = 0;                     // horizontal sweeps begun (the first needs no event)
  bool vertical_switch_ = false;         // in a vertical overlap switch
  core::MissionState state_ = core::MissionState::kIdle;
  std::int64_t next_progress_ = kSimT0Ns;
  std::int64_t next_log_ = kSimT0Ns;
  std::int64_t next_distance_ = kSimT0Ns;
};

}  // namespace saflip::sim
