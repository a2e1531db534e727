#include "saflip/fw/fw_config.hpp"

#include <arpa/inet.h>

#include <array>
#include <cmath>
#include <filesystem>

#include "saflip/camera/camera_file.hpp"
#include "saflip/camera/extrinsics_file.hpp"
#include "saflip/config/yaml_reader.hpp"
#include "saflip/ouster/ouster_metadata.hpp"

namespace saflip::fw {
namespace {

using config::detail::catching_yaml_errors;
using config::detail::Range;
using config::detail::Reader;
using config::detail::resolve_path;

constexpr double kNsPerS = 1e9;
constexpr std::array<const char*, 6> kMissionSections{"planner", "filter",   "mission",
                                                      "safety",  "geofence", "waypoints"};
constexpr std::array<const char*, 7> kDeviceKeys{"lidar",       "imu",     "mavlink",     "loop",
                                                 "calibration", "log_dir", "mission_file"};
// A simulator mission file's own sections: --mission accepts the file the operator rehearsed with.
constexpr std::array<const char*, 6> kSimSections{"name", "world", "lidar", "vehicle", "sim", "roi"};

// A non-empty plain string.
bool text(Reader& r, const YAML::Node& map, const char* key, const std::string& path, const std::string& expected,
          std::string& out) {
  const YAML::Node n = map[key];
  if (!n) {
    return true;
  }
  if (!n.IsScalar() || n.Scalar().empty()) {
    return r.fail(n, Reader::join(path, key), "expected " + expected + ", got " + Reader::describe(n));
  }
  out = n.Scalar();
  return true;
}

bool ipv4(Reader& r, const YAML::Node& map, const char* key, const std::string& path, std::string& out) {
  std::string v = out;
  if (!text(r, map, key, path, "a dotted IPv4 address", v)) {
    return false;
  }
  if (map[key]) {
    in_addr a{};
    if (inet_pton(AF_INET, v.c_str(), &a) != 1) {
      return r.fail(map[key], Reader::join(path, key), "expected a dotted IPv4 address, got '" + v + "'");
    }
  }
  out = v;
  return true;
}

bool port(Reader& r, const YAML::Node& map, const char* key, const std::string& path, std::uint16_t& out) {
  std::int64_t v = out;
  if (!r.integer(map, key, path, 1, 65535, v)) {
    return false;
  }
  out = static_cast<std::uint16_t>(v);
  return true;
}

bool byte_id(Reader& r, const YAML::Node& map, const char* key, const std::string& path, std::int64_t lo,
             std::uint8_t& out) {
  std::int64_t v = out;
  if (!r.integer(map, key, path, lo, 255, v)) {
    return false;
  }
  out = static_cast<std::uint8_t>(v);
  return true;
}

bool require(Reader& r, const YAML::Node& map, const char* key, const std::string& path, const std::string& expected) {
  if (!map[key]) {
    return r.fail_missing(map, Reader::join(path, key), expected);
  }
  return true;
}

bool read_lidar(Reader& r, const YAML::Node& root, const std::string& base_dir, LidarConfig& l) {
  const YAML::Node n = root["lidar"];
  if (!n) {
    return r.fail_missing(root, "lidar", "a map with model, port, ...");
  }
  if (!r.map_keys(n, "lidar", {"model", "port", "bind_address", "source_address", "ouster_metadata"})) {
    return false;
  }
  if (!require(r, n, "model", "lidar", "vlp16, puck-lite, vlp16-hires or ouster")) {
    return false;
  }
  std::string model;
  if (!r.choice(n, "model", "lidar", {"vlp16", "puck-lite", "vlp16-hires", "ouster"}, model)) {
    return false;
  }
  l.kind = model == "ouster" ? LidarModel::kOuster : LidarModel::kVelodyne;
  l.velodyne_model = model == "puck-lite"     ? drivers::velodyne::Model::kPuckLite
                     : model == "vlp16-hires" ? drivers::velodyne::Model::kVlp16HiRes
                                              : drivers::velodyne::Model::kVlp16;
  l.port = l.kind == LidarModel::kOuster ? 7502 : 2368;
  if (!port(r, n, "port", "lidar", l.port) || !ipv4(r, n, "bind_address", "lidar", l.bind_address) ||
      !ipv4(r, n, "source_address", "lidar", l.source_address)) {
    return false;
  }
  if (l.kind == LidarModel::kOuster) {
    std::string meta;
    if (!require(r, n, "ouster_metadata", "lidar", "the sensor's metadata JSON file (model: ouster)") ||
        !text(r, n, "ouster_metadata", "lidar", "a file path", meta)) {
      return false;
    }
    l.ouster_metadata = resolve_path(base_dir, meta);
    std::string why;
    if (!drivers::ouster::load_sensor_info(l.ouster_metadata, l.ouster, why)) {
      return r.fail(n["ouster_metadata"], "lidar.ouster_metadata", "expected Ouster sensor metadata: " + why);
    }
  } else if (n["ouster_metadata"]) {
    return r.fail(n["ouster_metadata"], "lidar.ouster_metadata",
                  "expected only with model: ouster, got it with model: " + model);
  }
  return true;
}

bool read_imu(Reader& r, const YAML::Node& root, ImuConfig& imu, std::vector<std::string>& warnings) {
  const YAML::Node n = root["imu"];
  if (!n) {
    return r.fail_missing(root, "imu", "a map with kind: dronecan (can_interface, node_id) or kind: none");
  }
  if (!r.map_keys(n, "imu", {"kind", "can_interface", "node_id"}) ||
      !require(r, n, "kind", "imu", "dronecan or none")) {
    return false;
  }
  std::string kind;
  if (!r.choice(n, "kind", "imu", {"dronecan", "none"}, kind)) {
    return false;
  }
  if (kind == "none") {
    imu.kind = ImuKind::kNone;
    if (n["can_interface"] || n["node_id"]) {
      const YAML::Node at = n["can_interface"] ? n["can_interface"] : n["node_id"];
      return r.fail(at, n["can_interface"] ? "imu.can_interface" : "imu.node_id",
                    "expected no CAN settings with kind: none");
    }
    warnings.push_back(r.file() +
                       ": imu.kind is none: no IMU is read, IMU staleness is not checked and scans are not deskewed");
    return true;
  }
  imu.kind = ImuKind::kDroneCan;
  std::int64_t node = 0;
  if (!text(r, n, "can_interface", "imu", "a CAN interface name such as can0", imu.can_interface) ||
      !require(r, n, "node_id", "imu", "the IMU's DroneCAN node id, 1..127") ||
      !r.integer(n, "node_id", "imu", 1, 127, node)) {
    return false;
  }
  if (imu.can_interface.size() >= 16) {  // IFNAMSIZ
    return r.fail(n["can_interface"], "imu.can_interface",
                  "expected an interface name shorter than 16 characters, got '" + imu.can_interface + "'");
  }
  imu.node_id = static_cast<std::uint8_t>(node);
  return true;
}

bool read_mavlink(Reader& r, const YAML::Node& root, MavlinkConfig& m) {
  const YAML::Node n = root["mavlink"];
  if (!n) {
    return r.fail_missing(root, "mavlink", "a map with transport and its udp or serial settings");
  }
  if (!r.map_keys(n, "mavlink",
                  {"transport", "udp", "serial", "sysid", "compid", "autopilot_sysid", "autopilot_compid",
                   "setpoint_rate_hz", "camera_compid", "heartbeat_timeout_s", "on_link_lost"}) ||
      !require(r, n, "transport", "mavlink", "udp or serial")) {
    return false;
  }
  std::string transport;
  std::string lost = "hold";
  double timeout_s = static_cast<double>(m.heartbeat_timeout_ns) / kNsPerS;
  if (!r.choice(n, "transport", "mavlink", {"udp", "serial"}, transport) ||
      !byte_id(r, n, "sysid", "mavlink", 1, m.sysid) || !byte_id(r, n, "compid", "mavlink", 1, m.compid) ||
      !byte_id(r, n, "autopilot_sysid", "mavlink", 0, m.autopilot_sysid) ||
      !byte_id(r, n, "autopilot_compid", "mavlink", 0, m.autopilot_compid) ||
      !r.number(n, "setpoint_rate_hz", "mavlink", Range{2.0, 100.0, true, false}, m.setpoint_rate_hz) ||
      !byte_id(r, n, "camera_compid", "mavlink", 1, m.camera_compid) ||
      !r.number(n, "heartbeat_timeout_s", "mavlink", Range{0.0, 60.0, true, false}, timeout_s) ||
      !r.choice(n, "on_link_lost", "mavlink", {"hold", "return"}, lost)) {
    return false;
  }
  m.heartbeat_timeout_ns = std::llround(timeout_s * kNsPerS);
  m.on_link_lost = lost == "return" ? LinkLost::kReturn : LinkLost::kHold;
  m.transport = transport == "serial" ? Transport::kSerial : Transport::kUdp;
  if (m.transport == Transport::kUdp) {
    if (n["serial"]) {
      return r.fail(n["serial"], "mavlink.serial", "expected no serial settings with transport: udp");
    }
    const YAML::Node u = n["udp"];
    if (!u) {
      return true;  // all defaults: listen on 0.0.0.0:14540, learn the peer
    }
    if (!r.map_keys(u, "mavlink.udp", {"bind_address", "port", "peer_address", "peer_port"}) ||
        !ipv4(r, u, "bind_address", "mavlink.udp", m.udp_bind_address) ||
        !port(r, u, "port", "mavlink.udp", m.udp_port) ||
        !ipv4(r, u, "peer_address", "mavlink.udp", m.udp_peer_address) ||
        !port(r, u, "peer_port", "mavlink.udp", m.udp_peer_port)) {
      return false;
    }
    if (u["peer_address"].IsDefined() != u["peer_port"].IsDefined()) {
      const YAML::Node at = u["peer_address"] ? u["peer_address"] : u["peer_port"];
      return r.fail(at, u["peer_address"] ? "mavlink.udp.peer_port" : "mavlink.udp.peer_address",
                    "expected peer_address and peer_port together (or neither: learn the peer)");
    }
    return true;
  }
  if (n["udp"]) {
    return r.fail(n["udp"], "mavlink.udp", "expected no udp settings with transport: serial");
  }
  const YAML::Node s = n["serial"];
  if (!s) {
    return r.fail_missing(n, "mavlink.serial", "device and baud with transport: serial");
  }
  std::int64_t baud = m.serial_baud;
  if (!r.map_keys(s, "mavlink.serial", {"device", "baud"}) ||
      !require(r, s, "device", "mavlink.serial", "a device path such as /dev/ttyACM0") ||
      !text(r, s, "device", "mavlink.serial", "a device path such as /dev/ttyACM0", m.serial_device) ||
      !r.integer(s, "baud", "mavlink.serial", 1200, 4'000'000, baud)) {
    return false;
  }
  static constexpr std::array<std::int64_t, 12> kBauds{9600,   19200,  38400,  57600,   115200,  230400,
                                                       460800, 500000, 921600, 1000000, 1500000, 3000000};
  bool known = false;
  for (const std::int64_t b : kBauds) {
    known = known || b == baud;
  }
  if (!known) {
    return r.fail(s["baud"], "mavlink.serial.baud",
                  "expected a termios baud rate (9600, 19200, 38400, 57600, 115200, 230400, 460800, 500000, 921600, "
                  "1000000, 1500000, 3000000), got " +
                      std::to_string(baud));
  }
  m.serial_baud = static_cast<std::uint32_t>(baud);
  return true;
}

bool read_loop(Reader& r, const YAML::Node& root, LoopConfig& l) {
  const YAML::Node n = root["loop"];
  if (!n) {
    return true;
  }
  std::int64_t priority = l.priority;
  std::int64_t cpu = l.cpu;
  const bool ok = r.map_keys(n, "loop", {"rate_hz", "priority", "cpu", "lock_memory"}) &&
                  r.number(n, "rate_hz", "loop", Range{1.0, 1000.0}, l.rate_hz) &&
                  r.integer(n, "priority", "loop", 0, 99, priority) && r.integer(n, "cpu", "loop", -1, 1023, cpu) &&
                  r.boolean(n, "lock_memory", "loop", l.lock_memory);
  l.priority = static_cast<int>(priority);
  l.cpu = static_cast<int>(cpu);
  return ok;
}

bool triple(Reader& r, const YAML::Node& map, const char* key, const std::string& path, const Range& range,
            Eigen::Vector3d& out) {
  const YAML::Node n = map[key];
  if (!n) {
    return true;
  }
  const std::string at = Reader::join(path, key);
  if (!n.IsSequence() || n.size() != 3) {
    return r.fail(n, at, "expected a list of 3 numbers in " + range.text() + ", got " + Reader::describe(n));
  }
  for (std::size_t i = 0; i < 3; ++i) {
    double v = 0.0;
    if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], v) || !std::isfinite(v) || !range.contains(v)) {
      return r.fail(n[i], at + "[" + std::to_string(i) + "]",
                    "expected a number in " + range.text() + ", got " + Reader::describe(n[i]));
    }
    out[static_cast<Eigen::Index>(i)] = v;
  }
  return true;
}

struct Calibration {
  Eigen::Vector3d lidar_xyz_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d lidar_rpy_deg = Eigen::Vector3d::Zero();
  bool fov = false;
  double hfov_deg = 0.0;
  double vfov_deg = 0.0;
  bool camera_yaw = false;
  double camera_yaw_deg = 0.0;
  bool extrinsics_from_file = false;
  Eigen::Isometry3d T_base_lidar_file = Eigen::Isometry3d::Identity();
};

// calibration.camera_file: the FOV from a saflip-calib camera file. The planner takes the raw
// image's FOV, through the distortion (the footprint and overlap are the images' as taken; the
// pinhole formula understates a barrel lens by degrees), as sim missions' camera.file does.
bool read_camera_file_key(Reader& r, const YAML::Node& n, const std::string& base_dir, Calibration& c) {
  std::string file;
  if (!text(r, n, "camera_file", "calibration", "a saflip-calib camera file (camera.yaml)", file)) {
    return false;
  }
  if (n["camera_fov"]) {
    return r.fail(n["camera_file"], "calibration.camera_file",
                  "expected the field of view once: either camera_file or camera_fov");
  }
  camera::CameraFile cam;
  std::string error;
  if (!camera::read_camera_file(resolve_path(base_dir, file), cam, error)) {
    return r.fail(n["camera_file"], "calibration.camera_file", "expected a usable saflip-calib camera file: " + error);
  }
  const camera::PlannerFov fov = camera::planner_fov(cam);
  c.fov = true;
  c.hfov_deg = fov.hfov_deg;
  c.vfov_deg = fov.vfov_deg;
  return true;
}

// calibration.extrinsics_file: T_base_lidar from saflip-calib lidar-camera's file, which holds it
// only when the tool was given the camera's mount (--camera-mount).
bool read_extrinsics_file_key(Reader& r, const YAML::Node& n, const std::string& base_dir, Calibration& c) {
  std::string file;
  if (!text(r, n, "extrinsics_file", "calibration", "a saflip-calib extrinsics file (extrinsics.yaml)", file)) {
    return false;
  }
  if (n["lidar_extrinsic"]) {
    return r.fail(n["extrinsics_file"], "calibration.extrinsics_file",
                  "expected the LiDAR's mount once: either extrinsics_file or lidar_extrinsic");
  }
  camera::ExtrinsicsFile e;
  std::string error;
  const std::string path = resolve_path(base_dir, file);
  if (!camera::read_extrinsics_file(path, e, error)) {
    return r.fail(n["extrinsics_file"], "calibration.extrinsics_file",
                  "expected a usable saflip-calib extrinsics file: " + error);
  }
  if (!e.has_T_base_lidar) {
    return r.fail(n["extrinsics_file"], "calibration.extrinsics_file",
                  "expected T_base_lidar in " + path +
                      " (it has T_camera_lidar only: run saflip-calib lidar-camera with --camera-mount)");
  }
  c.extrinsics_from_file = true;
  c.T_base_lidar_file = e.T_base_lidar;
  return true;
}

bool read_calibration(Reader& r, const YAML::Node& root, const std::string& base_dir, Calibration& c) {
  const YAML::Node n = root["calibration"];
  if (!n) {
    return true;
  }
  if (!r.map_keys(n, "calibration",
                  {"lidar_extrinsic", "extrinsics_file", "camera_fov", "camera_file", "camera_yaw_deg"})) {
    return false;
  }
  if (n["camera_file"] && !read_camera_file_key(r, n, base_dir, c)) {
    return false;
  }
  if (n["extrinsics_file"] && !read_extrinsics_file_key(r, n, base_dir, c)) {
    return false;
  }
  if (const YAML::Node e = n["lidar_extrinsic"]) {
    if (!r.map_keys(e, "calibration.lidar_extrinsic", {"xyz_m", "rpy_deg"}) ||
        !triple(r, e, "xyz_m", "calibration.lidar_extrinsic", Range{-10.0, 10.0}, c.lidar_xyz_m) ||
        !triple(r, e, "rpy_deg", "calibration.lidar_extrinsic", Range{-180.0, 180.0}, c.lidar_rpy_deg)) {
      return false;
    }
  }
  if (const YAML::Node f = n["camera_fov"]) {
    if (!r.map_keys(f, "calibration.camera_fov", {"hfov_deg", "vfov_deg"}) ||
        !require(r, f, "hfov_deg", "calibration.camera_fov", "a number in (0, 180)") ||
        !require(r, f, "vfov_deg", "calibration.camera_fov", "a number in (0, 180)") ||
        !r.number(f, "hfov_deg", "calibration.camera_fov", Range{0.0, 180.0, true, true}, c.hfov_deg) ||
        !r.number(f, "vfov_deg", "calibration.camera_fov", Range{0.0, 180.0, true, true}, c.vfov_deg)) {
      return false;
    }
    c.fov = true;
  }
  if (n["camera_yaw_deg"]) {
    c.camera_yaw = true;
    if (!r.number(n, "camera_yaw_deg", "calibration", Range{-180.0, 180.0}, c.camera_yaw_deg)) {
      return false;
    }
  }
  return true;
}

core::Transform transform_from(const Eigen::Vector3d& xyz_m, const Eigen::Vector3d& rpy_deg) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(core::deg_to_rad(rpy_deg.z()), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(core::deg_to_rad(rpy_deg.y()), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(core::deg_to_rad(rpy_deg.x()), Eigen::Vector3d::UnitX());
  core::Transform t = core::Transform::Identity();
  t.linear() = q.toRotationMatrix();
  t.translation() = xyz_m;
  return t;
}

// A mission file or a simulator mission file (its simulator sections are not read here).
bool load_mission_file(const std::string& path, config::MissionFile& out, std::string& error) {
  std::string text;
  if (!config::read_file_text(path, text, error)) {
    return false;
  }
  Reader mr(path);
  return catching_yaml_errors(path, error, [&] {
    const YAML::Node root = YAML::Load(text);
    if (!config::read_mission_document(mr, root, kSimSections, std::filesystem::path(path).parent_path().string(),
                                       out)) {
      error = mr.error();
      return false;
    }
    return true;
  });
}

bool read_all(Reader& r, const YAML::Node& root, const std::string& base_dir, const std::string& mission_override,
              const std::string& log_dir_override, FwConfig& c, std::string& error) {
  std::vector<const char*> keys{"version"};
  keys.insert(keys.end(), kDeviceKeys.begin(), kDeviceKeys.end());
  keys.insert(keys.end(), kMissionSections.begin(), kMissionSections.end());
  if (!r.map_keys(root, "", keys)) {
    return false;
  }
  if (!root["version"]) {
    return r.fail_missing(root, "version", "version: 1");
  }
  std::int64_t version = 0;
  if (!r.integer(root, "version", "", config::kFileVersion, config::kFileVersion, version)) {
    return false;
  }
  Calibration cal;
  std::string log_dir = "logs";
  std::string mission_file;
  if (!read_lidar(r, root, base_dir, c.lidar) || !read_imu(r, root, c.imu, c.warnings) ||
      !read_mavlink(r, root, c.mavlink) || !read_loop(r, root, c.loop) || !read_calibration(r, root, base_dir, cal) ||
      !text(r, root, "log_dir", "", "a folder path", log_dir) ||
      !text(r, root, "mission_file", "", "a mission file path", mission_file)) {
    return false;
  }
  c.T_base_lidar =
      cal.extrinsics_from_file ? cal.T_base_lidar_file : transform_from(cal.lidar_xyz_m, cal.lidar_rpy_deg);
  c.log_dir = log_dir_override.empty() ? resolve_path(base_dir, log_dir) : log_dir_override;

  // The mission: from exactly one place.
  const char* inline_key = nullptr;
  for (const char* s : kMissionSections) {
    if (inline_key == nullptr && root[s]) {
      inline_key = s;
    }
  }
  const bool has_inline = inline_key != nullptr;
  const std::string file = !mission_override.empty() ? mission_override
                           : mission_file.empty()    ? std::string()
                                                     : resolve_path(base_dir, mission_file);
  if (!file.empty()) {
    if (has_inline) {
      return r.fail(root[inline_key], inline_key,
                    "expected the mission in one place: it comes from " + file +
                        " (mission_file or --mission), so planner, filter, mission, safety, geofence and waypoints "
                        "belong there");
    }
    if (!load_mission_file(file, c.mission, error)) {
      return false;  // its own message, naming the mission file
    }
    c.mission_source = file;
  } else {
    if (!has_inline) {
      return r.fail_missing(root, "mission_file",
                            "a mission file (or --mission FILE, or the mission's sections inline)");
    }
    std::vector<const char*> extra{kDeviceKeys.begin(), kDeviceKeys.end()};
    if (!config::read_mission_document(r, root, extra, base_dir, c.mission)) {
      return false;
    }
    c.mission_source = r.file();
  }
  core::PlannerParams& p = c.mission.params;
  if (cal.fov) {
    p.view.hfov_rad = core::deg_to_rad(cal.hfov_deg);
    p.view.vfov_rad = core::deg_to_rad(cal.vfov_deg);
  }
  if (cal.camera_yaw) {
    p.view.camera_yaw_rad = core::deg_to_rad(cal.camera_yaw_deg);
  }
  if (core::check(p) != core::ParamsCheck::kOk) {
    return r.fail(root["calibration"], "calibration",
                  std::string("expected parameters the planner accepts: ") + core::to_string(core::check(p)));
  }
  return true;
}

}  // namespace

bool parse_fw_config(const std::string& yaml_text, const std::string& name, const std::string& base_dir,
                     const std::string& mission_override, const std::string& log_dir_override, FwConfig& out,
                     std::string& error) {
  Reader r(name);
  FwConfig parsed;
  parsed.source = name;
  std::string inner;  // an error from a file the configuration names (it has its own file:line)
  const bool ok = catching_yaml_errors(name, error, [&] {
    const YAML::Node root = YAML::Load(yaml_text);
    if (!read_all(r, root, base_dir, mission_override, log_dir_override, parsed, inner)) {
      error = inner.empty() ? r.error() : inner;
      return false;
    }
    return true;
  });
  if (ok) {
    out = std::move(parsed);
  }
  return ok;
}

bool load_fw_config(const std::string& path, const std::string& mission_override, const std::string& log_dir_override,
                    FwConfig& out, std::string& error) {
  std::string text;
  if (!config::read_file_text(path, text, error)) {
    return false;
  }
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  return parse_fw_config(text, path, base_dir, mission_override, log_dir_override, out, error);
}

}  // namespace saflip::fw
