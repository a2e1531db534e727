#include "saflip/sim/run/sim_runner.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>

#include "saflip/can_imu/dronecan_imu_source.hpp"
#include "saflip/lidar_source/packet_lidar_source.hpp"
#include "saflip/rt/flight_cycle.hpp"
#include "saflip/rt/log/flight_log.hpp"
#include "saflip/sim/report/report.hpp"
#include "saflip/sim/run/memory_links.hpp"
#include "saflip/sim/run/sim_imu.hpp"
#include "saflip/sim/run/sim_lidar.hpp"
#include "saflip/sim/scoring/captures.hpp"
#include "saflip/sim/scoring/ground_truth.hpp"
#include "saflip/sim/scoring/score.hpp"
#include "saflip/sim/vehicle/multirotor.hpp"
#include "saflip/sim/world/world.hpp"

namespace saflip::sim {

using rt::log::FlightLog;
namespace foxglove = rt::log::foxglove;
namespace {

constexpr std::int64_t kT0Ns = 1'000'000'000;
constexpr std::int64_t kVehicleStepNs = 5'000'000;  // 200 Hz dynamics
constexpr std::uint8_t kImuNode = 42;
constexpr std::uint8_t kSaflipNode = 10;

// The autopilot's side of the link: its pose estimate out, the reference in.
class Autopilot final : public hal::PoseSource, public hal::ReferenceSink {
 public:
  explicit Autopilot(Multirotor& v) : vehicle_(v) {}
  bool latest(hal::PoseEstimate& out) override {
    out.t_ns = now_ns;
    out.pose = vehicle_.estimate().to_pose();
    out.v_map_m_s = vehicle_.state().v_map_mps;
    out.valid = true;
    return true;
  }
  bool send(const hal::Reference& ref) override {
    vehicle_.set_reference(ref.pose);
    return true;
  }
  std::int64_t now_ns = 0;

 private:
  Multirotor& vehicle_;
};

bool build_mesh(const SimMission& m, TriangleMesh& mesh, std::string& error) {
  switch (m.world.kind) {
    case WorldKind::kPitWall:
      mesh = make_pit_wall(m.world.pit_wall, m.world.recession ? &*m.world.recession : nullptr);
      break;
    case WorldKind::kPlaneWall:
      mesh = make_plane_wall(m.world.plane_wall);
      break;
    case WorldKind::kBuilding:
      mesh = make_building(m.world.building);
      break;
    case WorldKind::kMesh:
      return load_mesh_file(m.world.mesh_path, m.world.mesh_options, mesh, error);
  }
  if (mesh.triangle_count() == 0) {
    error = m.source + ": world: the parameters give no surface";
    return false;
  }
  return true;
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

bool run_mission(const SimMission& m, const RunOptions& options, RunResult& result, std::string& error) {
  const auto wall_start = std::chrono::steady_clock::now();
  result = RunResult{};

  // --- world -----------------------------------------------------------------------------
  TriangleMesh mesh;
  if (!build_mesh(m, mesh, error)) {
    return false;
  }
  std::unique_ptr<World> world = World::create(std::move(mesh), error);
  if (!world) {
    error = m.source + ": world: " + error;
    return false;
  }

  // --- devices and the links the firmware reads them through --------------------------------
  MemoryDatagramLink lidar_link(512, drivers::velodyne::kPacketBytes, 32);
  MemoryCanBus can_bus(1024);
  SimLidarConfig lidar_cfg;
  lidar_cfg.encoder.model = m.lidar.model;
  lidar_cfg.encoder.rpm = m.lidar.rpm;
  lidar_cfg.encoder.product_id = m.lidar.model == drivers::velodyne::Model::kVlp16HiRes ? 0x24 : 0x22;
  lidar_cfg.T_base_sensor = m.lidar.T_base_sensor();
  lidar_cfg.range_noise_m = m.lidar.range_noise_m;
  lidar_cfg.max_range_m = m.lidar.max_range_m;
  lidar_cfg.seed = m.sim.seed * 7 + 1;
  Multirotor vehicle(m.vehicle, m.start, kT0Ns);
  SimVelodyne sim_lidar(*world, lidar_cfg, lidar_link, kT0Ns);
  SimImu sim_imu({kImuNode, m.sim.imu_rate_hz}, can_bus.a(), kT0Ns);

  // --- the flight software ------------------------------------------------------------------
  drivers::lidar_source::VelodyneSource lidar_source;
  drivers::velodyne::ScanConfig scan_cfg;
  scan_cfg.model = m.lidar.model;
  if (!lidar_source.init(scan_cfg, lidar_link)) {
    error = m.source + ": lidar: the scan assembler refused the configuration";
    return false;
  }
  drivers::can::dronecan::ImuSourceConfig imu_cfg;
  imu_cfg.imu_node_id = kImuNode;
  imu_cfg.own_node_id = kSaflipNode;
  imu_cfg.stale_after_ns = m.mission.params.safety.imu_max_age_ns;
  drivers::can::dronecan::DroneCanImuSource imu_source(can_bus.b(), imu_cfg, kT0Ns);
  Autopilot autopilot(vehicle);
  auto telemetry = std::make_unique<rt::TelemetryRing>();
  auto events = std::make_unique<rt::EventRing>();
  rt::CycleConfig cycle_cfg;
  cycle_cfg.T_base_sensor = lidar_cfg.T_base_sensor;
  auto cycle = std::make_unique<rt::FlightCycle>();
  if (!cycle->init(cycle_cfg, m.mission.params, m.mission.route,
                   {&lidar_source, &imu_source, &autopilot, &autopilot, telemetry.get(), events.get()})) {
    error = m.source + ": the flight software refused the mission (planner parameters or route)";
    return false;
  }

  // --- records ------------------------------------------------------------------------------
  FlightLog log;
  std::string out_dir = options.out_root + "/" + m.name;
  if (options.write_files) {
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) {
      error = out_dir + ": cannot create the output folder: " + ec.message();
      return false;
    }
    if (!log.open(out_dir + "/flight.mcap", error)) {
      return false;
    }
    std::vector<Eigen::Vector3d> lm;
    for (std::uint32_t i = 0; i < m.mission.route.count; ++i) {
      lm.push_back(m.mission.route.waypoints_map_m[i]);
    }
    log.landmarks(kT0Ns, lm);
  }
  CaptureDetector captures;
  std::vector<Eigen::Vector3d> path{vehicle.state().p_map_m};
  std::vector<double> cycle_us;
  std::vector<Eigen::Vector3f> scan_map;
  std::vector<Eigen::Vector2d> distance_series;
  std::vector<ReportEvent> report_events;
  const CameraModel camera{m.mission.params.view.hfov_rad, m.mission.params.view.vfov_rad,
                           m.mission.params.view.camera_yaw_rad};
  std::uint32_t reference_id = 0;
  core::ViewPose last_reference{};
  bool have_reference = false;
  int sweep_id = 0;              // horizontal sweeps begun (the first needs no event)
  bool vertical_switch = false;  // in a vertical overlap switch
  core::MissionState state = core::MissionState::kIdle;
  const auto cycle_period_ns = static_cast<std::int64_t>(1e9 / m.sim.cycle_hz);
  const auto t_end = kT0Ns + static_cast<std::int64_t>(m.sim.max_duration_s * 1e9);
  std::int64_t next_cycle = kT0Ns;
  std::int64_t next_progress = kT0Ns;
  std::int64_t next_log = kT0Ns;
  std::int64_t next_distance = kT0Ns;

  // The LiDAR is cast once per flight-software cycle over the steps since the last one (one
  // batch of a few thousand rays, split over the cores): the firmware reads packets only in its
  // cycle, so they need only exist by then.
  std::vector<TimedViewPose> lidar_track;
  lidar_track.reserve(static_cast<std::size_t>(cycle_period_ns / kVehicleStepNs) + 2);
  lidar_track.push_back({kT0Ns, vehicle.true_view_pose()});
  for (std::int64_t t = kT0Ns; t < t_end; t += kVehicleStepNs) {
    // Devices over one dynamics step.
    vehicle.step(kVehicleStepNs);
    const std::int64_t t1 = t + kVehicleStepNs;
    lidar_track.push_back({t1, vehicle.true_view_pose()});
    sim_imu.advance(t1, vehicle.state());
    can_bus.b().set_time(t1);
    autopilot.now_ns = t1;
    path.push_back(vehicle.state().p_map_m);

    if (t1 >= next_cycle) {
      sim_lidar.advance(lidar_track);
      lidar_track.erase(lidar_track.begin(), lidar_track.end() - 1);
      next_cycle += cycle_period_ns;
      const auto c0 = std::chrono::steady_clock::now();
      cycle->step(t1);
      const auto c1 = std::chrono::steady_clock::now();
      rt::TelemetryFrame f;
      while (telemetry->try_pop(f)) {
        if (f.planned) {
          cycle_us.push_back(std::chrono::duration<double, std::micro>(c1 - c0).count());
          if (options.write_files) {
            log.horizon(f.t_ns, std::span(f.horizon.data(), f.horizon_count));
            const hal::LidarScan& scan = cycle->planned_scan();
            const Eigen::Matrix3f R = cycle->planned_T_map_sensor().linear().cast<float>();
            const Eigen::Vector3f tr = cycle->planned_T_map_sensor().translation().cast<float>();
            scan_map.resize(scan.size());
            for (std::size_t i = 0; i < scan.size(); ++i) {
              scan_map[i] = R * scan.xyz_m()[i] + tr;
            }
            log.scan(f.t_ns, scan_map);
          }
        }
        if (f.has_reference && (!have_reference || !f.reference.p_map_m.isApprox(last_reference.p_map_m, 0.0) ||
                                f.reference.yaw_rad != last_reference.yaw_rad)) {
          ++reference_id;
          last_reference = f.reference;
          have_reference = true;
          if (options.write_files) {
            log.reference(f.t_ns, f.reference);
          }
        }
        state = f.state;
      }
      core::MissionEvent e;
      while (events->try_pop(e)) {
        const core::MissionState before =
            result.events.empty() ? core::MissionState::kIdle : result.events.back().state;
        result.events.push_back(e);
        if (e.reason == core::EventReason::kHorizontalSweep) {
          ++sweep_id;
          vertical_switch = false;
        } else if (e.reason == core::EventReason::kVerticalSwitch) {
          vertical_switch = true;
        }
        std::string text = std::string(core::to_string(e.reason));
        if (e.veto != core::VetoReason::kNone) {
          text += std::string(" (") + core::to_string(e.veto) + ")";
        }
        if (e.stale != core::StaleSensor::kNone) {
          text += std::string(" (") + core::to_string(e.stale) + ")";
        }
        report_events.push_back(
            {static_cast<double>(e.t_ns - kT0Ns) * 1e-9, std::string(core::to_string(e.state)) + ": " + text});
        if (options.write_files) {
          log.event(e.t_ns, core::to_string(before), core::to_string(e.state), text,
                    e.state == core::MissionState::kHold || e.state == core::MissionState::kAbort
                        ? foxglove::LogLevel::kWarning
                        : foxglove::LogLevel::kInfo);
        }
      }
    }
    // An image is a view pose the vehicle really reached; only surface-relative view poses are
    // images (TRANSIT and INSPECT), not the straight legs home. Overlaps pair images of one
    // horizontal sweep (DESIGN 7.1): transit and vertical-switch images belong to none (-1).
    if (have_reference && (state == core::MissionState::kTransit || state == core::MissionState::kInspect)) {
      const int sweep = state == core::MissionState::kInspect && !vertical_switch ? sweep_id : -1;
      if (captures.update(t1, vehicle.true_view_pose(), reference_id, last_reference, sweep) && options.write_files) {
        log.capture(t1, static_cast<std::uint32_t>(captures.captures().size() - 1), vehicle.true_view_pose(),
                    foxglove::Rgba{0.2, 0.6, 1.0, 1.0});
      }
    }
    if (options.write_files && t1 >= next_log) {
      next_log += 100'000'000;
      log.vehicle_pose(t1, vehicle.true_pose());
      log.pose_estimate(t1, vehicle.estimate().to_pose());
    }
    if (t1 >= next_distance && state == core::MissionState::kInspect) {
      next_distance += 500'000'000;
      const auto d = true_viewing_distance(*world, camera, vehicle.true_view_pose(), 150.0);
      if (d) {
        distance_series.emplace_back(static_cast<double>(t1 - kT0Ns) * 1e-9, *d);
      }
    }
    if (options.progress && t1 >= next_progress) {
      next_progress += 1'000'000'000;
      options.progress(static_cast<double>(t1 - kT0Ns) * 1e-9, state, cycle->planner().mission().landmark(),
                       m.mission.route.count);
    }
    if (state == core::MissionState::kDone || state == core::MissionState::kAbort) {
      break;
    }
  }
  const double sim_s = static_cast<double>(path.size() - 1) * static_cast<double>(kVehicleStepNs) * 1e-9;

  // --- score --------------------------------------------------------------------------------
  ScoringParams sp;
  sp.camera = camera;
  sp.d_view_m = m.mission.params.view.d_view_m;
  const std::vector<SurfaceSample> roi = m.roi.polygon_xy_m.empty()
                                             ? std::vector<SurfaceSample>{}
                                             : sample_roi_surface(world->mesh(), m.roi, 1.0, m.sim.seed);
  const FlightScore score = score_flight(*world, sp, captures.captures(), path, roi);
  MissionMetrics& mm = result.metrics;
  mm.take(score);
  mm.landmarks_total = static_cast<int>(m.mission.route.count);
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
  result.final_state = state;
  mm.final_state = core::to_string(state);
  mm.duration_s = sim_s;
  mm.planner_cycle_us = compute_stats(cycle_us);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  mm.sim_speedup = result.wall_s > 0.0 ? sim_s / result.wall_s : 0.0;
  result.lidar_packets = sim_lidar.packets();
  result.imu_samples = sim_imu.samples();
  result.out_dir = out_dir;

  // --- files --------------------------------------------------------------------------------
  if (options.write_files) {
    if (!log.close(error) || !write_metrics_json(out_dir + "/metrics.json", mm, error)) {
      return false;
    }
    ReportData data;
    data.title = "saflip mission " + m.name;
    for (std::size_t i = 0; i < path.size(); i += 20) {
      data.path_m.push_back(path[i]);
    }
    for (std::uint32_t i = 0; i < m.mission.route.count; ++i) {
      data.landmarks_m.push_back(m.mission.route.waypoints_map_m[i]);
    }
    data.top_view_outlines_xy = outlines(m);
    data.unroller = FaceUnroller(face_axis(m));
    data.viewing_distance_series = distance_series;
    data.d_view_m = sp.d_view_m;
    data.gamma_h = m.mission.params.view.gamma_h;
    data.metrics = to_json(mm);
    data.events = report_events;
    add_scored_captures(data, *world, sp, captures.captures(), score, kT0Ns);
    if (!write_report_html(out_dir + "/report.html", data, error)) {
      return false;
    }
  }
  return true;
}

}  // namespace saflip::sim
