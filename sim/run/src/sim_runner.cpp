#include "saflip/sim/run/sim_runner.hpp"

#include <chrono>
#include <memory>

#include "saflip/rt/executive.hpp"
#include "saflip/sim/run/capture_images.hpp"
#include "saflip/sim/run/flight_recorder.hpp"
#include "saflip/sim/run/mission_outcome.hpp"
#include "saflip/sim/run/sim_clock.hpp"
#include "saflip/sim/run/sim_rig.hpp"
#include "saflip/sim/run/wall_timed_task.hpp"

namespace saflip::sim {

bool run_mission(const SimMission& m, const RunOptions& options, RunResult& result, std::string& error) {
  const auto wall_start = std::chrono::steady_clock::now();
  result = RunResult{};

  SimRig rig;
  if (!build_rig(m, rig, error)) {
    return false;
  }
  WallTimedTask task(*rig.task);
  FlightRecorder recorder(m, options, rig, task);
  if (!recorder.open(error)) {
    return false;
  }

  // The flight: the firmware's executive, paced by simulated time.
  const auto t_end = kSimT0Ns + static_cast<std::int64_t>(m.sim.max_duration_s * 1e9);
  SimClock clock(rig, recorder, t_end);
  rt::ExecutiveConfig exec_cfg;
  exec_cfg.rate_hz = m.sim.cycle_hz;
  if (const char* bad = rt::Executive::check(exec_cfg)) {
    error = m.source + ": sim: cycle_hz: " + bad;
    return false;
  }
  auto executive = std::make_unique<rt::Executive>(clock, exec_cfg);
  clock.stop_with(*executive);
  executive->run(task);
  clock.finish();

  const FlightScore score = score_mission(m, rig, recorder, result);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.metrics.sim_speedup = result.wall_s > 0.0 ? result.metrics.duration_s / result.wall_s : 0.0;

  if (!options.write_files) {
    return true;
  }
  if (!recorder.close(error) || !write_mission_files(m, rig, recorder, score, result, error)) {
    return false;
  }
  if (!options.images && !m.sim.images) {
    return true;
  }
  const std::vector<SurfaceSample> roi = m.roi.polygon_xy_m.empty()
                                             ? std::vector<SurfaceSample>{}
                                             : sample_roi_surface(rig.world->mesh(), m.roi, 1.0, m.sim.seed);
  return write_capture_images(m, *rig.world, recorder.captures(), recorder.path(), kSimT0Ns, kVehicleStepNs, roi,
                              recorder.out_dir(), error);
}

}  // namespace saflip::sim
