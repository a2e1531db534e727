#include "saflip/sim/run/sim_rig.hpp"

#include <utility>

namespace saflip::sim {
namespace {

constexpr std::uint8_t kImuNode = 42;
constexpr std::uint8_t kSaflipNode = 10;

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

}  // namespace

bool InProcessAutopilot::latest(hal::PoseEstimate& out) {
  out.t_ns = now_ns_;
  out.pose = vehicle_.estimate().to_pose();
  out.v_map_m_s = vehicle_.state().v_map_mps;
  out.valid = true;
  return true;
}

bool InProcessAutopilot::send(const hal::Reference& ref) {
  vehicle_.set_reference(ref.pose);
  return true;
}

bool build_rig(const SimMission& m, SimRig& rig, std::string& error) {
  TriangleMesh mesh;
  if (!build_mesh(m, mesh, error)) {
    return false;
  }
  rig.world = World::create(std::move(mesh), error);
  if (!rig.world) {
    error = m.source + ": world: " + error;
    return false;
  }

  rig.lidar_link = std::make_unique<MemoryDatagramLink>(512, drivers::velodyne::kPacketBytes, 32);
  rig.can_bus = std::make_unique<MemoryCanBus>(1024);
  SimLidarConfig lidar_cfg;
  lidar_cfg.encoder.model = m.lidar.model;
  lidar_cfg.encoder.rpm = m.lidar.rpm;
  lidar_cfg.encoder.product_id = m.lidar.model == drivers::velodyne::Model::kVlp16HiRes ? 0x24 : 0x22;
  lidar_cfg.T_base_sensor = m.lidar.T_base_sensor();
  lidar_cfg.range_noise_m = m.lidar.range_noise_m;
  lidar_cfg.max_range_m = m.lidar.max_range_m;
  lidar_cfg.seed = m.sim.seed * 7 + 1;
  rig.vehicle = std::make_unique<Multirotor>(m.vehicle, m.start, kSimT0Ns);
  rig.lidar = std::make_unique<SimVelodyne>(*rig.world, lidar_cfg, *rig.lidar_link, kSimT0Ns);
  rig.imu = std::make_unique<SimImu>(SimImuConfig{kImuNode, m.sim.imu_rate_hz}, rig.can_bus->a(), kSimT0Ns);
  rig.autopilot = std::make_unique<InProcessAutopilot>(*rig.vehicle);
  rig.autopilot->set_time(kSimT0Ns);

  rig.lidar_source = std::make_unique<drivers::lidar_source::VelodyneSource>();
  drivers::velodyne::ScanConfig scan_cfg;
  scan_cfg.model = m.lidar.model;
  if (!rig.lidar_source->init(scan_cfg, *rig.lidar_link)) {
    error = m.source + ": lidar: the scan assembler refused the configuration";
    return false;
  }
  drivers::can::dronecan::ImuSourceConfig imu_cfg;
  imu_cfg.imu_node_id = kImuNode;
  imu_cfg.own_node_id = kSaflipNode;
  imu_cfg.stale_after_ns = m.mission.params.safety.imu_max_age_ns;
  rig.imu_source = std::make_unique<drivers::can::dronecan::DroneCanImuSource>(rig.can_bus->b(), imu_cfg, kSimT0Ns);
  rig.telemetry = std::make_unique<rt::TelemetryRing>();
  rig.events = std::make_unique<rt::EventRing>();
  rt::CycleConfig cycle_cfg;
  cycle_cfg.T_base_sensor = lidar_cfg.T_base_sensor;
  rig.cycle = std::make_unique<rt::FlightCycle>();
  if (!rig.cycle->init(cycle_cfg, m.mission.params, m.mission.route,
                       {rig.lidar_source.get(), rig.imu_source.get(), rig.autopilot.get(), rig.autopilot.get(),
                        rig.telemetry.get(), rig.events.get()})) {
    error = m.source + ": the flight software refused the mission (planner parameters or route)";
    return false;
  }
  rig.task = std::make_unique<FlightCycleTask>(*rig.cycle);
  return true;
}

}  // namespace saflip::sim
