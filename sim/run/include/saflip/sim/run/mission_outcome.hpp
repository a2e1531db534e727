#pragma once
// The end of `saflip sim run` (and of `saflip sim serve`): scores a recorded flight from ground
// truth (DESIGN 7.1) into the run's metrics, then writes metrics.json and report.html beside the
// flight log. The *_record forms take the records however they were made (sim run's recorder,
// or sim serve watching the real firmware over its links); the others read sim run's recorder.
//
// Host code: allocates; one thread.

#include <span>
#include <string>

#include "saflip/sim/report/report.hpp"
#include "saflip/sim/run/flight_recorder.hpp"
#include "saflip/sim/run/sim_rig.hpp"
#include "saflip/sim/run/sim_runner.hpp"
#include "saflip/sim/scoring/score.hpp"

namespace saflip::sim {

/// What scoring reads of one flight. Views: the owner outlives the calls below.
struct FlightRecordView {
  CameraModel camera;
  std::span<const Capture> captures;                 // in capture order, true poses
  std::span<const Eigen::Vector3d> path;             // true positions, one per kVehicleStepNs from take-off
  std::span<const double> planned_cycle_us;          // planner cycle times (empty: not measured here)
  std::span<const Eigen::Vector2d> distance_series;  // (t_s, true viewing distance)
  std::span<const ReportEvent> report_events;
  std::span<const core::MissionEvent> events;  // mission events in order (landmarks in order)
  core::MissionState state = core::MissionState::kIdle;
  double duration_s = 0.0;
  std::string out_dir;
};

/// Fills result.metrics, events, final state and out_dir from `record`. O(captures x rays +
/// region samples).
FlightScore score_flight_record(const SimMission& m, const World& world, const FlightRecordView& record,
                                RunResult& result);
/// Writes <record.out_dir>/metrics.json and report.html. False with `error` naming the file.
bool write_flight_record_files(const SimMission& m, const World& world, const FlightRecordView& record,
                               const FlightScore& score, const RunResult& result, std::string& error);

/// Fills result.metrics, events and final state from the recorder's records. O(captures x rays +
/// region samples).
FlightScore score_mission(const SimMission& m, const SimRig& rig, const FlightRecorder& recorder, RunResult& result);

/// Writes <out_dir>/metrics.json and report.html. False with `error` naming the file.
bool write_mission_files(const SimMission& m, const SimRig& rig, const FlightRecorder& recorder,
                         const FlightScore& score, const RunResult& result, std::string& error);

}  // namespace saflip::sim
