#pragma once
// `saflip sim run`: flies one mission in the simulated world, faster than real time, with the
// flight software's own cycle (rt_loop FlightCycle) reading simulated devices through the
// firmware's decoders (sim_rig.hpp), paced by the firmware's own executive (rt_loop/executive)
// over a simulated clock whose sleeps step the world (sim_clock.hpp, DESIGN 6); then scores the
// flight from ground truth (DESIGN 7.1) and writes out/<name>/metrics.json, report.html and
// flight.mcap (flight_recorder.hpp, mission_outcome.hpp).
//
// Host code: allocates at set-up and for its records; one thread.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "saflip/core/mission_events.hpp"
#include "saflip/sim/run/sim_mission.hpp"
#include "saflip/sim/scoring/metrics.hpp"

namespace saflip::sim {

struct RunOptions {
  std::string out_root = "out";  // files go to <out_root>/<mission name>/
  bool write_files = true;
  bool images = false;  // render the camera's image at every capture (also sim.images)
  /// Called about every simulated second with (sim time s, state, current landmark, total).
  std::function<void(double, core::MissionState, std::uint32_t, std::uint32_t)> progress;
};

struct RunResult {
  MissionMetrics metrics;
  std::string out_dir;
  std::vector<core::MissionEvent> events;
  core::MissionState final_state = core::MissionState::kIdle;
  double wall_s = 0.0;
  std::uint64_t lidar_packets = 0;
  std::uint64_t imu_samples = 0;
};

/// Runs the mission to DONE or ABORT or sim.max_duration_s. False with `error` when the world
/// cannot be built, the flight software refuses the configuration, or a file cannot be written.
bool run_mission(const SimMission& mission, const RunOptions& options, RunResult& result, std::string& error);

}  // namespace saflip::sim
