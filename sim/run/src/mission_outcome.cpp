#include "saflip/sim/run/mission_outcome.hpp"

#include <algorithm>

#include "saflip/sim/report/report.hpp"

namespace saflip::sim {
namespace {

ScoringParams scoring_params(const SimMission& m, const FlightRecorder& recorder) {
  ScoringParams sp;
  sp.camera = recorder.camera();
  sp.d_view_m = m.mission.params.view.d_view_m;
  return sp;
}

std::vector<Eigen::Vector2d> face_axis(const SimMission& m) {
  std::vector<Eigen::Vector2d> axis;
  if (m.world.kind == WorldKind::kPitWall) {
    const double half = m.world.pit_wall.length_m / 2.0;
    for (double s = -half; s <= half + 1e-9; s += 2.0) {
      const Eigen::Vector3d p = pit_wall_point(m.world.pit_wall, s, 0.0, 0.0);
      axis.emplace_back(p.x(), p.y());
    }
  } else {
    for (std::uint32_t i = 0; i < m.mission.route.count; ++i) {
      axis.emplace_back(m.mission.route.waypoints_map_m[i].head<2>());
    }
  }
  return axis;
}

std::vector<std::vector<Eigen::Vector2d>> outlines(const SimMission& m) {
  std::vector<std::vector<Eigen::Vector2d>> out;
  if (m.world.kind != WorldKind::kPitWall) {
    return out;
  }
  const PitWallParams& p = m.world.pit_wall;
  const double half = p.length_m / 2.0;
  for (int b = 0; b <= p.benches; ++b) {
    std::vector<Eigen::Vector2d> line;
    const double z = std::min(b * p.bench_height_m, p.benches * p.bench_height_m - 1e-6);
    const double u = pit_face_u(p, z);
    for (double s = -half; s <= half + 1e-9; s += 4.0) {
      line.emplace_back(pit_wall_point(p, s, u, z).head<2>());
    }
    out.push_back(std::move(line));
  }
  return out;
}

}  // namespace

FlightScore score_mission(const SimMission& m, const SimRig& rig, const FlightRecorder& recorder, RunResult& result) {
  const ScoringParams sp = scoring_params(m, recorder);
  const std::vector<SurfaceSample> roi = m.roi.polygon_xy_m.empty()
                                             ? std::vector<SurfaceSample>{}
                                             : sample_roi_surface(rig.world->mesh(), m.roi, 1.0, m.sim.seed);
  FlightScore score = score_flight(*rig.world, sp, recorder.captures(), recorder.path(), roi);
  MissionMetrics& mm = result.metrics;
  mm.take(score);
  mm.landmarks_total = static_cast<int>(m.mission.route.count);
  result.events = recorder.events();
  std::uint32_t expected = 0;
  for (const auto& e : result.events) {
    if (e.reason == core::EventReason::kFirstLandmarkReached || e.reason == core::EventReason::kLandmarkReached) {
      // In order: the event's landmark is the next target, one past the one just reached.
      if (e.landmark == expected + 1 || (e.landmark == expected && expected + 1 == m.mission.route.count)) {
        ++mm.landmarks_reached;
      }
      ++expected;
    }
  }
  result.final_state = recorder.state();
  mm.final_state = core::to_string(recorder.state());
  mm.duration_s = recorder.duration_s();
  mm.planner_cycle_us = compute_stats(recorder.planned_cycle_us());
  result.lidar_packets = rig.lidar->packets();
  result.imu_samples = rig.imu->samples();
  result.out_dir = recorder.out_dir();
  return score;
}

bool write_mission_files(const SimMission& m, const SimRig& rig, const FlightRecorder& recorder,
                         const FlightScore& score, const RunResult& result, std::string& error) {
  const std::string& out_dir = recorder.out_dir();
  if (!write_metrics_json(out_dir + "/metrics.json", result.metrics, error)) {
    return false;
  }
  const ScoringParams sp = scoring_params(m, recorder);
  ReportData data;
  data.title = "saflip mission " + m.name;
  const auto& path = recorder.path();
  for (std::size_t i = 0; i < path.size(); i += 20) {
    data.path_m.push_back(path[i]);
  }
  for (std::uint32_t i = 0; i < m.mission.route.count; ++i) {
    data.landmarks_m.push_back(m.mission.route.waypoints_map_m[i]);
  }
  data.top_view_outlines_xy = outlines(m);
  data.unroller = FaceUnroller(face_axis(m));
  data.viewing_distance_series = recorder.distance_series();
  data.d_view_m = sp.d_view_m;
  data.gamma_h = m.mission.params.view.gamma_h;
  data.metrics = to_json(result.metrics);
  data.events = recorder.report_events();
  add_scored_captures(data, *rig.world, sp, recorder.captures(), score, kSimT0Ns);
  return write_report_html(out_dir + "/report.html", data, error);
}

}  // namespace saflip::sim
