#pragma once
// metrics.json (issue 6, DESIGN 7.1): exactly these keys, numbers in SI units, a statistic with
// no samples written as null (JSON has no NaN):
//   viewing_distance_error_m {mean, p95, max}, forward_overlap {median, p5},
//   side_overlap {median, p5}, coverage, min_clearance_m, landmarks_reached, landmarks_total,
//   returned_home, final_state, captures, duration_s, path_length_m, sim_speedup,
//   planner_cycle_us {median, p99}.
// Host code: allocates; any thread.

#include <cstddef>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "saflip/sim/scoring/score.hpp"
#include "saflip/sim/scoring/stats.hpp"

namespace saflip::sim {

struct MissionMetrics {
  Stats viewing_distance_error_m;
  Stats forward_overlap;
  Stats side_overlap;
  double coverage = std::numeric_limits<double>::quiet_NaN();
  double min_clearance_m = std::numeric_limits<double>::quiet_NaN();
  // Where on the true path the clearance minimum is (batch tables; not in metrics.json).
  Eigen::Vector3d min_clearance_at_m = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  int landmarks_reached = 0;
  int landmarks_total = 0;
  bool returned_home = false;
  std::string final_state;
  std::size_t captures = 0;
  double duration_s = 0.0;
  double path_length_m = 0.0;
  double sim_speedup = std::numeric_limits<double>::quiet_NaN();
  Stats planner_cycle_us;

  /// Copies the ground-truth parts of a flight score (captures counted from it).
  void take(const FlightScore& score);
};

nlohmann::json to_json(const MissionMetrics& m);

/// Writes metrics.json (pretty-printed). False with a message naming the path on I/O error.
bool write_metrics_json(const std::string& path, const MissionMetrics& m, std::string& error);

}  // namespace saflip::sim
