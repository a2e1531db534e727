#include <cstdio>
#include <string>

#include "saflip/core/planner_params.hpp"
#include "saflip/sim/serve/serve_runner.hpp"

namespace saflip::sim {
namespace {

const char* model_key(drivers::velodyne::Model m) {
  switch (m) {
    case drivers::velodyne::Model::kPuckLite:
      return "puck-lite";
    case drivers::velodyne::Model::kVlp16HiRes:
      return "vlp16-hires";
    case drivers::velodyne::Model::kVlp16:
      break;
  }
  return "vlp16";
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// A YAML double-quoted scalar (paths may hold ':' or '#').
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string fw_config_yaml(const SimMission& m, const ServeOptions& o, const std::string& mission_abs,
                           const std::string& log_dir_abs) {
  const Eigen::Vector3d& xyz = m.lidar.mount_m;
  const Eigen::Vector3d& rpy = m.lidar.mount_rpy_rad;
  const core::ViewParams& v = m.mission.params.view;
  std::string y;
  y += "# saflip-fw configuration written by `saflip sim serve` for mission " + m.name + ":\n";
  y += "# its simulated VLP-16, DroneCAN IMU and " +
       std::string(o.autopilot == AutopilotKind::kPx4 ? "PX4" : "ArduPilot") + " autopilot on this machine.\n";
  y += "version: 1\n";
  y += "lidar: {model: " + std::string(model_key(m.lidar.model)) + ", port: " + std::to_string(o.lidar_port) +
       ", bind_address: " + o.fw_address + "}\n";
  y += "imu: {kind: dronecan, can_interface: " + o.can_iface + ", node_id: " + std::to_string(o.imu_node_id) + "}\n";
  y += "mavlink:\n";
  y += "  transport: udp\n";
  y += "  udp: {bind_address: " + o.fw_address + ", port: " + std::to_string(o.fw_mavlink_port) + "}\n";
  y += "  sysid: 1\n  compid: 191\n  autopilot_sysid: 1\n  autopilot_compid: 1\n";
  y += "  setpoint_rate_hz: 20\n  camera_compid: 100\n  heartbeat_timeout_s: 3\n  on_link_lost: hold\n";
  // No SCHED_FIFO or memory locking: a workstation or the UML harness, not the flight computer.
  y += "loop: {rate_hz: " + num(m.sim.cycle_hz) + ", priority: 0, cpu: -1, lock_memory: false}\n";
  y += "calibration:\n";
  y += "  lidar_extrinsic: {xyz_m: [" + num(xyz.x()) + ", " + num(xyz.y()) + ", " + num(xyz.z()) + "], rpy_deg: [" +
       num(core::rad_to_deg(rpy.x())) + ", " + num(core::rad_to_deg(rpy.y())) + ", " + num(core::rad_to_deg(rpy.z())) +
       "]}\n";
  y += "  camera_fov: {hfov_deg: " + num(core::rad_to_deg(v.hfov_rad)) +
       ", vfov_deg: " + num(core::rad_to_deg(v.vfov_rad)) + "}\n";
  y += "  camera_yaw_deg: " + num(core::rad_to_deg(v.camera_yaw_rad)) + "\n";
  y += "log_dir: " + quoted(log_dir_abs) + "\n";
  y += "mission_file: " + quoted(mission_abs) + "\n";
  return y;
}

}  // namespace saflip::sim
