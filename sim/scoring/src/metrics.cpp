#include "saflip/sim/scoring/metrics.hpp"

#include <cmath>

#include "write_file.hpp"

namespace saflip::sim {
namespace {

nlohmann::json number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

void MissionMetrics::take(const FlightScore& s) {
  viewing_distance_error_m = s.viewing_distance_error_m;
  forward_overlap = s.forward_overlap;
  side_overlap = s.side_overlap;
  coverage = s.coverage;
  min_clearance_m = s.min_clearance_m;
  min_clearance_at_m = s.min_clearance_at_m;
  path_length_m = s.path_length_m;
  returned_home = s.returned_home;
  captures = s.per_capture.size();
}

nlohmann::json to_json(const MissionMetrics& m) {
  nlohmann::json j;
  j["viewing_distance_error_m"] = {{"mean", number(m.viewing_distance_error_m.mean)},
                                   {"p95", number(m.viewing_distance_error_m.p95)},
                                   {"max", number(m.viewing_distance_error_m.max)}};
  j["forward_overlap"] = {{"median", number(m.forward_overlap.median)}, {"p5", number(m.forward_overlap.p5)}};
  j["side_overlap"] = {{"median", number(m.side_overlap.median)}, {"p5", number(m.side_overlap.p5)}};
  j["coverage"] = number(m.coverage);
  j["min_clearance_m"] = number(m.min_clearance_m);
  j["landmarks_reached"] = m.landmarks_reached;
  j["landmarks_total"] = m.landmarks_total;
  j["returned_home"] = m.returned_home;
  j["final_state"] = m.final_state;
  j["captures"] = m.captures;
  j["duration_s"] = number(m.duration_s);
  j["path_length_m"] = number(m.path_length_m);
  j["sim_speedup"] = number(m.sim_speedup);
  j["planner_cycle_us"] = {{"median", number(m.planner_cycle_us.median)}, {"p99", number(m.planner_cycle_us.p99)}};
  return j;
}

bool write_metrics_json(const std::string& path, const MissionMetrics& m, std::string& error) {
  return detail::write_file(path, to_json(m).dump(2) + "\n", error);
}

}  // namespace saflip::sim
