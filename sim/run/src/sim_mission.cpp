#include "saflip/sim/run/sim_mission.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "saflip/camera/camera_file.hpp"
#include "saflip/camera/extrinsics_file.hpp"

namespace saflip::sim {
namespace {

using config::detail::catching_yaml_errors;
using config::detail::Range;
using config::detail::Reader;

constexpr std::array<const char*, 7> kSimSections{"name", "world", "lidar", "vehicle", "sim", "roi", "camera"};
constexpr double kDeg = std::numbers::pi / 180.0;
const Range kAny{-1e9, 1e9};

bool read_vector(Reader& r, const YAML::Node& map, const char* key, const std::string& path, std::size_t n,
                 std::vector<double>& out) {
  const YAML::Node node = map[key];
  if (!node) {
    return true;
  }
  const std::string expected = "a list of " + std::to_string(n) + " numbers";
  if (!node.IsSequence() || node.size() != n) {
    return r.fail(node, Reader::join(path, key), "expected " + expected + ", got " + Reader::describe(node));
  }
  out.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double v = 0.0;
    if (!node[i].IsScalar() || !YAML::convert<double>::decode(node[i], v) || !std::isfinite(v)) {
      return r.fail(node[i], Reader::join(path, key), "expected " + expected + ", got " + Reader::describe(node[i]));
    }
    out[i] = v;
  }
  return true;
}

bool read_string(Reader& r, const YAML::Node& map, const char* key, const std::string& path, std::string& out) {
  const YAML::Node node = map[key];
  if (!node) {
    return true;
  }
  if (!node.IsScalar() || node.Scalar().empty()) {
    return r.fail(node, Reader::join(path, key), "expected a non-empty text, got " + Reader::describe(node));
  }
  out = node.Scalar();
  return true;
}

bool read_bool(Reader& r, const YAML::Node& map, const char* key, const std::string& path, bool& out) {
  const YAML::Node node = map[key];
  if (!node) {
    return true;
  }
  bool v = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v)) {
    return r.fail(node, Reader::join(path, key), "expected true or false, got " + Reader::describe(node));
  }
  out = v;
  return true;
}

bool read_seed(Reader& r, const YAML::Node& map, const std::string& path, std::uint64_t& out) {
  std::int64_t seed = static_cast<std::int64_t>(out);
  if (!r.integer(map, "seed", path, 0, 1'000'000'000'000, seed)) {
    return false;
  }
  out = static_cast<std::uint64_t>(seed);
  return true;
}

bool read_pit_wall(Reader& r, const YAML::Node& n, PitWallParams& p) {
  const std::string path = "world.pit_wall";
  if (!n) {
    return true;
  }
  if (!r.map_keys(
          n, path,
          {"bench_height_m", "face_angle_deg", "berm_width_m", "benches", "length_m", "floor_width_m", "crest_width_m",
           "curvature_per_m", "roughness_m", "roughness_wavelength_m", "resolution_m", "seed"})) {
    return false;
  }
  std::int64_t benches = p.benches;
  const bool ok = r.number(n, "bench_height_m", path, {1.0, 60.0}, p.bench_height_m) &&
                  r.number(n, "face_angle_deg", path, {10.0, 90.0, false, true}, p.face_angle_deg) &&
                  r.number(n, "berm_width_m", path, {0.0, 100.0}, p.berm_width_m) &&
                  r.integer(n, "benches", path, 1, 20, benches) &&
                  r.number(n, "length_m", path, {10.0, 5000.0}, p.length_m) &&
                  r.number(n, "floor_width_m", path, {5.0, 1000.0}, p.floor_width_m) &&
                  r.number(n, "crest_width_m", path, {1.0, 1000.0}, p.crest_width_m) &&
                  r.number(n, "curvature_per_m", path, {-0.05, 0.05}, p.curvature_per_m) &&
                  r.number(n, "roughness_m", path, {0.0, 5.0}, p.roughness_m) &&
                  r.number(n, "roughness_wavelength_m", path, {0.5, 100.0}, p.roughness_wavelength_m) &&
                  r.number(n, "resolution_m", path, {0.25, 20.0}, p.resolution_m) && read_seed(r, n, path, p.seed);
  p.benches = static_cast<int>(benches);
  if (ok) {
    const std::string why = validate_pit_wall(p);
    if (!why.empty()) {
      return r.fail(n, path, "expected a buildable pit wall: " + why);
    }
  }
  return ok;
}

bool read_recession(Reader& r, const YAML::Node& n, std::optional<Recession>& out) {
  const std::string path = "world.recession";
  if (!n) {
    return true;
  }
  Recession rec;
  if (!r.map_keys(n, path, {"max_m", "centre_s_m", "half_width_m", "vertical_taper"}) ||
      !r.number(n, "max_m", path, {0.0, 50.0}, rec.max_m) || !r.number(n, "centre_s_m", path, kAny, rec.centre_s_m) ||
      !r.number(n, "half_width_m", path, {1.0, 5000.0}, rec.half_width_m) ||
      !r.number(n, "vertical_taper", path, {0.0, 1.0}, rec.vertical_taper)) {
    return false;
  }
  out = rec;
  return true;
}

bool read_plane_wall(Reader& r, const YAML::Node& n, PlaneWallParams& p) {
  const std::string path = "world.plane_wall";
  if (!n) {
    return true;
  }
  return r.map_keys(n, path,
                    {"width_m", "height_m", "ground_depth_m", "gap_width_m", "gap_centre_x_m", "resolution_m"}) &&
         r.number(n, "width_m", path, {1.0, 5000.0}, p.width_m) &&
         r.number(n, "height_m", path, {1.0, 500.0}, p.height_m) &&
         r.number(n, "ground_depth_m", path, {1.0, 5000.0}, p.ground_depth_m) &&
         r.number(n, "gap_width_m", path, {0.0, 5000.0}, p.gap_width_m) &&
         r.number(n, "gap_centre_x_m", path, kAny, p.gap_centre_x_m) &&
         r.number(n, "resolution_m", path, {0.25, 100.0}, p.resolution_m);
}

bool read_building(Reader& r, const YAML::Node& n, BuildingParams& p) {
  const std::string path = "world.building";
  if (!n) {
    return true;
  }
  const bool ok =
      r.map_keys(n, path,
                 {"x_min_m", "x_max_m", "y_min_m", "y_max_m", "height_m", "ground_margin_m", "resolution_m"}) &&
      r.number(n, "x_min_m", path, kAny, p.x_min_m) && r.number(n, "x_max_m", path, kAny, p.x_max_m) &&
      r.number(n, "y_min_m", path, kAny, p.y_min_m) && r.number(n, "y_max_m", path, kAny, p.y_max_m) &&
      r.number(n, "height_m", path, {1.0, 500.0}, p.height_m) &&
      r.number(n, "ground_margin_m", path, {1.0, 5000.0}, p.ground_margin_m) &&
      r.number(n, "resolution_m", path, {0.25, 100.0}, p.resolution_m);
  if (ok && !(p.x_min_m < p.x_max_m && p.y_min_m < p.y_max_m)) {
    return r.fail(n, path, "expected x_min_m < x_max_m and y_min_m < y_max_m");
  }
  return ok;
}

bool read_world(Reader& r, const YAML::Node& root, const std::string& base_dir, WorldSpec& w) {
  const YAML::Node n = root["world"];
  if (!n) {
    return r.fail_missing(root, "world", "a world section (kind: pit_wall | plane_wall | building | mesh)");
  }
  if (!r.map_keys(n, "world", {"kind", "pit_wall", "recession", "plane_wall", "building", "mesh"})) {
    return false;
  }
  std::string kind = "pit_wall";
  if (!r.choice(n, "kind", "world", {"pit_wall", "plane_wall", "building", "mesh"}, kind)) {
    return false;
  }
  w.kind = kind == "pit_wall"     ? WorldKind::kPitWall
           : kind == "plane_wall" ? WorldKind::kPlaneWall
           : kind == "building"   ? WorldKind::kBuilding
                                  : WorldKind::kMesh;
  if (!read_pit_wall(r, n["pit_wall"], w.pit_wall) || !read_recession(r, n["recession"], w.recession) ||
      !read_plane_wall(r, n["plane_wall"], w.plane_wall) || !read_building(r, n["building"], w.building)) {
    return false;
  }
  if (w.recession && w.kind != WorldKind::kPitWall) {
    return r.fail(n["recession"], "world.recession", "expected only with kind: pit_wall");
  }
  if (w.kind == WorldKind::kMesh) {
    const YAML::Node m = n["mesh"];
    if (!m) {
      return r.fail_missing(n, "world.mesh", "a mesh section with a path (OBJ, PLY or STL)");
    }
    if (!r.map_keys(m, "world.mesh", {"path", "scale", "y_up"}) ||
        !read_string(r, m, "path", "world.mesh", w.mesh_path) ||
        !r.number(m, "scale", "world.mesh", {1e-6, 1e6, true, false}, w.mesh_options.scale) ||
        !read_bool(r, m, "y_up", "world.mesh", w.mesh_options.y_up)) {
      return false;
    }
    if (w.mesh_path.empty()) {
      return r.fail_missing(m, "world.mesh.path", "the site model's file name");
    }
    const std::filesystem::path p(w.mesh_path);
    if (p.is_relative() && !base_dir.empty()) {
      w.mesh_path = (std::filesystem::path(base_dir) / p).string();
    }
  }
  return true;
}

// lidar.extrinsics_file: the mount from saflip-calib lidar-camera's T_base_lidar (made with
// --camera-mount), as saflip-fw's calibration.extrinsics_file reads it.
bool read_lidar_extrinsics(Reader& r, const YAML::Node& n, const std::string& base_dir, LidarSpec& l) {
  if (n["mount_m"] || n["mount_rpy_deg"]) {
    return r.fail(n["extrinsics_file"], "lidar.extrinsics_file",
                  "expected the mount once: either extrinsics_file or mount_m / mount_rpy_deg");
  }
  std::string file;
  if (!read_string(r, n, "extrinsics_file", "lidar", file)) {
    return false;
  }
  std::filesystem::path path(file);
  if (path.is_relative() && !base_dir.empty()) {
    path = std::filesystem::path(base_dir) / path;
  }
  camera::ExtrinsicsFile e;
  std::string error;
  if (!camera::read_extrinsics_file(path.string(), e, error)) {
    return r.fail(n["extrinsics_file"], "lidar.extrinsics_file", "expected a usable extrinsics file: " + error);
  }
  if (!e.has_T_base_lidar) {
    return r.fail(
        n["extrinsics_file"], "lidar.extrinsics_file",
        "expected T_base_lidar in " + path.string() + " (saflip-calib lidar-camera --camera-mount writes it)");
  }
  l.mount_m = e.T_base_lidar.translation();
  // LidarSpec composes Rz(yaw) Ry(pitch) Rx(roll): the same Z-Y-X angles back, pitch in [-90, 90].
  const Eigen::Matrix3d R = e.T_base_lidar.rotation();
  l.mount_rpy_rad = Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
                                    std::atan2(R(1, 0), R(0, 0)));
  return true;
}

bool read_lidar(Reader& r, const YAML::Node& root, const std::string& base_dir, LidarSpec& l) {
  const YAML::Node n = root["lidar"];
  if (!n) {
    return true;
  }
  std::string model = "vlp16";
  std::vector<double> mount;
  std::vector<double> rpy;
  if (!r.map_keys(n, "lidar",
                  {"model", "rpm", "mount_m", "mount_rpy_deg", "extrinsics_file", "range_noise_m", "max_range_m"}) ||
      !read_vector(r, n, "mount_rpy_deg", "lidar", 3, rpy) ||
      !r.choice(n, "model", "lidar", {"vlp16", "puck-lite", "vlp16-hires"}, model) ||
      !r.number(n, "rpm", "lidar", {300.0, 1200.0}, l.rpm) || !read_vector(r, n, "mount_m", "lidar", 3, mount) ||
      !r.number(n, "range_noise_m", "lidar", {0.0, 1.0}, l.range_noise_m) ||
      !r.number(n, "max_range_m", "lidar", {5.0, 130.0}, l.max_range_m)) {
    return false;
  }
  drivers::velodyne::parse_model(model, l.model);
  if (!mount.empty()) {
    l.mount_m = {mount[0], mount[1], mount[2]};
  }
  if (!rpy.empty()) {
    for (int i = 0; i < 3; ++i) {
      if (std::abs(rpy[static_cast<std::size_t>(i)]) > 90.0) {
        return r.fail(n["mount_rpy_deg"], "lidar.mount_rpy_deg", "expected angles in [-90, 90] degrees");
      }
    }
    l.mount_rpy_rad = Eigen::Vector3d(rpy[0], rpy[1], rpy[2]) * kDeg;
  }
  return !n["extrinsics_file"] || read_lidar_extrinsics(r, n, base_dir, l);
}

bool read_vehicle(Reader& r, const YAML::Node& root, VehicleParams& v, core::ViewPose& start) {
  const YAML::Node n = root["vehicle"];
  if (!n) {
    return r.fail_missing(root, "vehicle", "a vehicle section with start: [x, y, z, yaw_deg]");
  }
  const std::string path = "vehicle";
  std::vector<double> s;
  std::vector<double> wind;
  double yaw_rate_deg = v.limits.yaw_rate_max_rps / kDeg;
  double yaw_noise_deg = v.noise.yaw_std_rad / kDeg;
  if (!r.map_keys(n, path,
                  {"start", "speed_max_mps", "vertical_speed_max_mps", "accel_max_mps2", "yaw_rate_max_deg_s",
                   "wind_mean_mps", "gust_std_mps", "seed", "position_noise_m", "bias_std_m", "yaw_noise_deg"}) ||
      !read_vector(r, n, "start", path, 4, s) ||
      !r.number(n, "speed_max_mps", path, {0.1, 30.0}, v.limits.speed_max_mps) ||
      !r.number(n, "vertical_speed_max_mps", path, {0.1, 15.0}, v.limits.vertical_speed_max_mps) ||
      !r.number(n, "accel_max_mps2", path, {0.1, 20.0}, v.limits.accel_max_mps2) ||
      !r.number(n, "yaw_rate_max_deg_s", path, {1.0, 360.0}, yaw_rate_deg) ||
      !read_vector(r, n, "wind_mean_mps", path, 3, wind) ||
      !r.number(n, "gust_std_mps", path, {0.0, 15.0}, v.wind.gust_std_mps) ||
      read_seed(r, n, path, v.wind.seed) == false ||
      !r.number(n, "position_noise_m", path, {0.0, 5.0}, v.noise.position_std_m) ||
      !r.number(n, "bias_std_m", path, {0.0, 5.0}, v.noise.bias_std_m) ||
      !r.number(n, "yaw_noise_deg", path, {0.0, 10.0}, yaw_noise_deg)) {
    return false;
  }
  if (s.empty()) {
    return r.fail_missing(n, "vehicle.start", "the start pose [x, y, z, yaw_deg] in map");
  }
  start = {{s[0], s[1], s[2]}, core::wrap_pi(s[3] * kDeg)};
  v.limits.yaw_rate_max_rps = yaw_rate_deg * kDeg;
  v.noise.yaw_std_rad = yaw_noise_deg * kDeg;
  v.noise.seed = v.wind.seed + 1;
  if (!wind.empty()) {
    v.wind.mean_mps = {wind[0], wind[1], wind[2]};
  }
  const std::string why = v.validate();
  if (!why.empty()) {
    return r.fail(n, path, "expected parameters a vehicle can fly: " + why);
  }
  return true;
}

bool read_sim(Reader& r, const YAML::Node& root, SimSettings& s) {
  const YAML::Node n = root["sim"];
  if (!n) {
    return true;
  }
  std::int64_t width = s.image_width;
  std::int64_t height = s.image_height;
  std::int64_t supersample = s.image_supersample;
  const bool ok = r.map_keys(n, "sim",
                             {"max_duration_s", "cycle_hz", "imu_rate_hz", "seed", "images", "image_width",
                              "image_height", "image_noise", "exposure_s", "image_supersample"}) &&
                  r.number(n, "max_duration_s", "sim", {1.0, 86400.0}, s.max_duration_s) &&
                  r.number(n, "cycle_hz", "sim", {5.0, 500.0}, s.cycle_hz) &&
                  r.number(n, "imu_rate_hz", "sim", {10.0, 1000.0}, s.imu_rate_hz) && read_seed(r, n, "sim", s.seed) &&
                  r.boolean(n, "images", "sim", s.images) && r.integer(n, "image_width", "sim", 64, 8192, width) &&
                  r.integer(n, "image_height", "sim", 48, 8192, height) &&
                  r.number(n, "image_noise", "sim", {0.0, 50.0}, s.image_noise) &&
                  r.number(n, "exposure_s", "sim", {0.0, 0.5}, s.exposure_s) &&
                  r.integer(n, "image_supersample", "sim", 1, 4, supersample);
  s.image_width = static_cast<int>(width);
  s.image_height = static_cast<int>(height);
  s.image_supersample = static_cast<int>(supersample);
  return ok;
}

bool read_roi(Reader& r, const YAML::Node& root, RegionOfInterest& roi) {
  const YAML::Node n = root["roi"];
  if (!n) {
    return true;
  }
  std::vector<std::vector<double>> poly;
  if (!r.map_keys(n, "roi", {"polygon", "z_min_m", "z_max_m", "kinds"}) ||
      (n["polygon"] && !r.tuples(n, "polygon", "roi", 2, 3, 256, poly)) ||
      !r.number(n, "z_min_m", "roi", kAny, roi.z_min_m) || !r.number(n, "z_max_m", "roi", kAny, roi.z_max_m)) {
    return false;
  }
  for (const auto& p : poly) {
    roi.polygon_xy_m.emplace_back(p[0], p[1]);
  }
  if (!(roi.z_min_m < roi.z_max_m)) {
    return r.fail(n, "roi.z_min_m", "expected z_min_m < z_max_m");
  }
  const YAML::Node kinds = n["kinds"];
  if (kinds) {
    if (!kinds.IsSequence()) {
      return r.fail(kinds, "roi.kinds", "expected a list of surface kinds (face, berm, ground, roof)");
    }
    for (const auto& k : kinds) {
      const std::string v = k.IsScalar() ? k.Scalar() : "";
      if (v == "face") {
        roi.kinds.push_back(SurfaceKind::kFace);
      } else if (v == "berm") {
        roi.kinds.push_back(SurfaceKind::kBerm);
      } else if (v == "ground") {
        roi.kinds.push_back(SurfaceKind::kGround);
      } else if (v == "roof") {
        roi.kinds.push_back(SurfaceKind::kRoof);
      } else {
        return r.fail(k, "roi.kinds", "expected one of: face, berm, ground, roof, got " + Reader::describe(k));
      }
    }
  }
  return true;
}

bool valid_name(const std::string& s) {
  if (s.empty() || s.size() > 64) {
    return false;
  }
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
    if (!ok) {
      return false;
    }
  }
  return true;
}

// `camera: {file: PATH}`: the FOV from a saflip-calib camera file instead of planner.hfov_deg /
// vfov_deg. The planner takes the raw image's FOV, through the distortion: its footprint and
// overlap are the images' as taken, and the pinhole formula understates a barrel lens by degrees.
// The calibrated camera in the renderer's terms: its pixel origin is the top-left pixel's corner,
// OpenCV's (the camera file's) the top-left pixel's centre.
Intrinsics render_intrinsics(const camera::Intrinsics& k) {
  Intrinsics out;
  out.width = k.width_px;
  out.height = k.height_px;
  out.fx = k.fx;
  out.fy = k.fy;
  out.cx = k.cx + 0.5;
  out.cy = k.cy + 0.5;
  out.model = k.model == camera::Model::kFisheye ? DistortionModel::kEquidistant : DistortionModel::kRadTan;
  out.d = k.dist;
  return out;
}

bool read_camera_fov(Reader& r, const YAML::Node& root, const std::string& base_dir, core::ViewParams& view,
                     SimSettings& sim) {
  const YAML::Node cam = root["camera"];
  if (!cam) {
    return true;
  }
  if (!cam.IsMap() || !r.map_keys(cam, "camera", {"file"}) || !cam["file"] || !cam["file"].IsScalar()) {
    return r.error().empty() ? r.fail(cam, "camera", "expected {file: PATH} naming a saflip-calib camera file") : false;
  }
  const YAML::Node planner = root["planner"];
  if (planner.IsMap() && (planner["hfov_deg"] || planner["vfov_deg"])) {
    return r.fail(cam, "camera.file", "give the FOV once: either camera.file or planner.hfov_deg/vfov_deg");
  }
  std::filesystem::path path(cam["file"].Scalar());
  if (path.is_relative() && !base_dir.empty()) {
    path = std::filesystem::path(base_dir) / path;
  }
  camera::CameraFile file;
  std::string error;
  if (!camera::read_camera_file(path.string(), file, error)) {
    return r.fail(cam["file"], "camera.file", error);
  }
  const camera::PlannerFov fov = camera::planner_fov(file);
  view.hfov_rad = fov.hfov_deg * kDeg;
  view.vfov_rad = fov.vfov_deg * kDeg;
  sim.camera = render_intrinsics(file.intrinsics);
  return true;
}

}  // namespace

core::Transform LidarSpec::T_base_sensor() const {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(mount_rpy_rad.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(mount_rpy_rad.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(mount_rpy_rad.x(), Eigen::Vector3d::UnitX());
  return core::make_transform(mount_m, q);
}

bool parse_sim_mission(const std::string& yaml_text, const std::string& name, const std::string& base_dir,
                       SimMission& out, std::string& error) {
  Reader r(name);
  SimMission m;
  m.source = name;
  const bool read_ok = catching_yaml_errors(name, error, [&] {
    const YAML::Node root = YAML::Load(yaml_text);
    if (!root.IsMap()) {
      error = name + ": expected a mission document (a map of sections), got " + Reader::describe(root);
      return false;
    }
    bool ok = config::read_mission_document(r, root, kSimSections, base_dir, m.mission);
    ok = ok && read_camera_fov(r, root, base_dir, m.mission.params.view, m.sim);
    ok = ok && read_string(r, root, "name", "", m.name) && read_world(r, root, base_dir, m.world) &&
         read_lidar(r, root, base_dir, m.lidar) && read_vehicle(r, root, m.vehicle, m.start) &&
         read_sim(r, root, m.sim) && read_roi(r, root, m.roi);
    if (ok && m.name.empty()) {
      ok = r.fail_missing(root, "name", "the mission's name (letters, digits, '-', '_'): it names out/<name>/");
    }
    if (ok && !valid_name(m.name)) {
      ok = r.fail(root["name"], "name",
                  "expected letters, digits, '-' or '_' only (it names a folder), got '" + m.name + "'");
    }
    if (!ok) {
      error = r.error();
    }
    return ok;
  });
  if (read_ok) {
    out = std::move(m);
  }
  return read_ok;
}

bool load_sim_mission(const std::string& path, SimMission& out, std::string& error) {
  std::string text;
  if (!config::read_file_text(path, text, error)) {
    return false;
  }
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_sim_mission(text, path, dir, out, error);
}

}  // namespace saflip::sim
