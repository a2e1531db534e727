#pragma once
// saflip-fw's configuration file (DESIGN 8, issue 10). YAML, `version: 1`; every key checked, an
// unknown key, a wrong type, a missing required key or a value out of range stops the load with
// one message "FILE:LINE: key 'a.b': expected ..., got ...". Relative paths are resolved against
// the configuration file's folder. deploy/saflip.yaml is the commented example.
//
//   version: 1
//   lidar:
//     model: vlp16                  # vlp16 | puck-lite | vlp16-hires | ouster   (required)
//     port: 2368                    # UDP data port, 1..65535
//     bind_address: 0.0.0.0         # dotted IPv4
//     source_address: 192.168.1.201 # optional: only datagrams from this sender
//     ouster_metadata: os1.json     # required for ouster: the sensor's metadata JSON
//   imu:                            # required: the DroneCAN IMU, or `kind: none`
//     kind: dronecan                # dronecan | none (none: no IMU staleness check; a warning)
//     can_interface: can0
//     node_id: 42                   # the IMU's DroneCAN node id, 1..127
//   mavlink:
//     transport: udp                # udp | serial
//     udp: {bind_address: 0.0.0.0, port: 14540, peer_address: 127.0.0.1, peer_port: 14580}
//                                   # peer optional: learned from the autopilot's first heartbeat
//     serial: {device: /dev/ttyACM0, baud: 921600}
//     sysid: 1                      # ours: the vehicle's system id, 1..255
//     compid: 191                   # ours: MAV_COMP_ID_ONBOARD_COMPUTER
//     autopilot_sysid: 1            # whose heartbeat counts; 0: the first autopilot heard
//     autopilot_compid: 1
//     setpoint_rate_hz: 20          # (2, 100]: PX4 needs more than 2 Hz to stay in OFFBOARD
//     camera_compid: 100            # MAV_COMP_ID_CAMERA
//     heartbeat_timeout_s: 3        # (0, 60]
//     on_link_lost: hold            # hold | return (return after safety.hold_timeout_s)
//   loop:
//     rate_hz: 50                   # [1, 1000]
//     priority: 0                   # SCHED_FIFO 1..99; 0: normal scheduling
//     cpu: -1                       # pin to this CPU; -1: no pinning
//     lock_memory: true
//   calibration:                    # saflip-calib's files, or the same figures typed by hand
//     extrinsics_file: extrinsics.yaml   # T_base_lidar (saflip-calib lidar-camera --camera-mount)
//     lidar_extrinsic: {xyz_m: [0, 0, 0.15], rpy_deg: [0, 10, 0]}   # ... or T_base_lidar typed
//     camera_file: camera.yaml           # the raw image's FOV (saflip-calib intrinsics)
//     camera_fov: {hfov_deg: 69.4, vfov_deg: 45}                    # ... or typed; overrides planner's
//     camera_yaw_deg: 0                                              # camera about body z
//   log_dir: logs                   # flight log and captures.csv
//   mission_file: mission.yaml      # the mission: a mission file or a simulator mission file
//   # ... or the mission's own sections right here (planner, filter, mission, safety, geofence,
//   # waypoints: the keys of rt_loop/config's planner_config.hpp). Exactly one of the two.
//
// Host and start-up code only (allocates, uses yaml-cpp). Thread-safe (no shared state).

#include <cstdint>
#include <string>
#include <vector>

#include "saflip/config/planner_config.hpp"
#include "saflip/core/pose.hpp"
#include "saflip/ouster/ouster_scan.hpp"
#include "saflip/velodyne/velodyne_packet.hpp"

namespace saflip::fw {

enum class LidarModel : std::uint8_t { kVelodyne, kOuster };
enum class ImuKind : std::uint8_t { kDroneCan, kNone };
enum class Transport : std::uint8_t { kUdp, kSerial };
enum class LinkLost : std::uint8_t { kHold, kReturn };

struct LidarConfig {
  LidarModel kind = LidarModel::kVelodyne;
  drivers::velodyne::Model velodyne_model = drivers::velodyne::Model::kVlp16;
  std::uint16_t port = 2368;
  std::string bind_address = "0.0.0.0";
  std::string source_address;            // empty: any
  std::string ouster_metadata;           // resolved path
  drivers::ouster::SensorInfo ouster{};  // parsed from ouster_metadata
};

struct ImuConfig {
  ImuKind kind = ImuKind::kDroneCan;
  std::string can_interface = "can0";
  std::uint8_t node_id = 0;
};

struct MavlinkConfig {
  Transport transport = Transport::kUdp;
  std::string udp_bind_address = "0.0.0.0";
  std::uint16_t udp_port = 14540;
  std::string udp_peer_address;  // empty: learned
  std::uint16_t udp_peer_port = 0;
  std::string serial_device;
  std::uint32_t serial_baud = 921600;
  std::uint8_t sysid = 1;
  std::uint8_t compid = 191;
  std::uint8_t autopilot_sysid = 1;
  std::uint8_t autopilot_compid = 1;
  double setpoint_rate_hz = 20.0;
  std::uint8_t camera_compid = 100;
  std::int64_t heartbeat_timeout_ns = 3'000'000'000;
  LinkLost on_link_lost = LinkLost::kHold;
};

struct LoopConfig {
  double rate_hz = 50.0;
  int priority = 0;
  int cpu = -1;
  bool lock_memory = true;
};

struct FwConfig {
  std::string source;  // the configuration file
  LidarConfig lidar{};
  ImuConfig imu{};
  MavlinkConfig mavlink{};
  LoopConfig loop{};
  core::Transform T_base_lidar = core::Transform::Identity();
  std::string mission_source;  // where the mission came from (a file, or the configuration)
  config::MissionFile mission{};
  std::string log_dir;                // resolved
  std::vector<std::string> warnings;  // accepted, but the operator should know (imu: none)
};

/// Loads and checks the configuration and the mission: `mission_override` (--mission) replaces the
/// configuration's mission_file (and may stand in for a configuration without one); `log_dir_override`
/// (--log-dir) its log_dir. Opens no device; reads the files it names (mission, Ouster metadata).
/// False with one message in `error`.
bool load_fw_config(const std::string& path, const std::string& mission_override, const std::string& log_dir_override,
                    FwConfig& out, std::string& error);

/// The same from text; `base_dir` resolves relative paths.
bool parse_fw_config(const std::string& yaml_text, const std::string& name, const std::string& base_dir,
                     const std::string& mission_override, const std::string& log_dir_override, FwConfig& out,
                     std::string& error);

}  // namespace saflip::fw
