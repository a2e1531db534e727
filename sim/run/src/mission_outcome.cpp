#include "saflip/sim/run/mission_outcome.hpp"

#include <algorithm>

#include "saflip/sim/report/report.hpp"
#include "saflip/sim/scoring/image_scores_csv.hpp"

namespace saflip::sim {
namespace {

ScoringParams scoring_params(const SimMission& m, const CameraModel& camera) {
  ScoringParams sp;
  sp.camera = camera;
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

FlightRecordView record_of(const FlightRecorder& recorder) {
  FlightRecordView v;
  v.camera = recorder.camera();
  v.captures = recorder.captures();
  v.path = recorder.path();
  v.planned_cycle_us = recorder.planned_cycle_us();
  v.distance_series = recorder.distance_series();
  v.report_events = recorder.report_events();
  v.events = recorder.events();
  v.state = recorder.state();
  v.duration_s = recorder.duration_s();
  v.out_dir = recorder.out_dir();
  return v;
}

}  // namespace

FlightScore score_flight_record(const SimMission& m, const World& world, const FlightRecordView& record,
                                RunResult& result) {
  const ScoringParams sp = scoring_params(m, record.camera);
  const std::vector<SurfaceSample> roi = m.roi.polygon_xy_m.empty()
                                             ? std::vector<SurfaceSample>{}
                                             : sample_roi_surface(world.mesh(), m.roi, 1.0, m.sim.seed);
  FlightScore score = score_flight(world, sp, record.captures, record.path, roi);
  MissionMetrics& mm = result.metrics;
  mm.take(score);
  mm.landmarks_total = static_cast<int>(m.mission.route.count);
  result.events.assign(record.events.begin(), record.events.end());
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
  result.final_state = record.state;
  mm.final_state = core::to_string(record.state);
  mm.duration_s = record.duration_s;
  mm.planner_cycle_us = compute_stats(record.planned_cycle_us);
  result.out_dir = record.out_dir;
  return score;
}

bool write_flight_record_files(const SimMission& m, const World& world, const FlightRecordView& record,
                               const FlightScore& score, const RunResult& result, std::string& error) {
  const std::string& out_dir = record.out_dir;
  if (!write_metrics_json(out_dir + "/metrics.json", result.metrics, error)) {
    return false;
  }
  const ScoringParams sp = scoring_params(m, record.camera);
  if (!write_image_scores_csv(out_dir + "/image_scores.csv", record.captures, score, sp.d_view_m, kSimT0Ns, error)) {
    return false;
  }
  ReportData data;
  data.title = "saflip mission " + m.name;
  for (std::size_t i = 0; i < record.path.size(); i += 20) {
    data.path_m.push_back(record.path[i]);
  }
  for (std::uint32_t i = 0; i < m.mission.route.count; ++i) {
    data.landmarks_m.push_back(m.mission.route.waypoints_map_m[i]);
  }
  data.top_view_outlines_xy = outlines(m);
  data.unroller = FaceUnroller(face_axis(m));
  data.viewing_distance_series.assign(record.distance_series.begin(), record.distance_series.end());
  data.d_view_m = sp.d_view_m;
  data.gamma_h = m.mission.params.view.gamma_h;
  data.metrics = to_json(result.metrics);
  data.events.assign(record.report_events.begin(), record.report_events.end());
  add_scored_captures(data, world, sp, record.captures, score, kSimT0Ns);
  return write_report_html(out_dir + "/report.html", data, error);
}

FlightScore score_mission(const SimMission& m, const SimRig& rig, const FlightRecorder& recorder, RunResult& result) {
  FlightScore score = score_flight_record(m, *rig.world, record_of(recorder), result);
  result.lidar_packets = rig.lidar->packets();
  result.imu_samples = rig.imu->samples();
  return score;
}

bool write_mission_files(const SimMission& m, const SimRig& rig, const FlightRecorder& recorder,
                         const FlightScore& score, const RunResult& result, std::string& error) {
  return write_flight_record_files(m, *rig.world, record_of(recorder), score, result, error);
}

}  // namespace saflip::sim
