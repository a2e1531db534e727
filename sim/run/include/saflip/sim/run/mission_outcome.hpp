#pragma once
// The end of `saflip sim run`: scores a recorded flight from ground truth (DESIGN 7.1) into the
// run's metrics, then writes metrics.json and report.html beside the flight log.
//
// Host code: allocates; one thread.

#include <string>

#include "saflip/sim/run/flight_recorder.hpp"
#include "saflip/sim/run/sim_rig.hpp"
#include "saflip/sim/run/sim_runner.hpp"
#include "saflip/sim/scoring/score.hpp"

namespace saflip::sim {

/// Fills result.metrics, events and final state from the recorder's records. O(captures x rays +
/// region samples).
FlightScore score_mission(const SimMission& m, const SimRig& rig, const FlightRecorder& recorder, RunResult& result);

/// Writes <out_dir>/metrics.json and report.html. False with `error` naming the file.
bool write_mission_files(const SimMission& m, const SimRig& rig, const FlightRecorder& recorder,
                         const FlightScore& score, const RunResult& result, std::string& error);

}  // namespace saflip::sim
