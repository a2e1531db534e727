#include "saflip/config/planner_config.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "saflip/config/qgc_plan.hpp"
#include "saflip/config/yaml_reader.hpp"

namespace saflip::config {
namespace {

using detail::catching_yaml_errors;
using detail::Range;
using detail::Reader;

constexpr double kNsPerS = 1e9;

bool read_planner(Reader& r, const YAML::Node& root, core::ViewParams& v) {
  const YAML::Node n = root["planner"];
  if (!n) {
    return true;
  }
  if (!r.map_keys(n, "planner",
                  {"d_view_m", "hfov_deg", "vfov_deg", "gamma_h", "gamma_v", "horizon", "camera_yaw_deg", "face_span_m",
                   "distance_at_ref", "hov_at_level_distance", "limit_image_shift", "rule"})) {
    return false;
  }
  double hfov_deg = core::rad_to_deg(v.hfov_rad);
  double vfov_deg = core::rad_to_deg(v.vfov_rad);
  double cam_deg = core::rad_to_deg(v.camera_yaw_rad);
  std::int64_t horizon = v.horizon;
  std::string rule = v.rule == core::StepRule::kPaper ? "paper" : "saflip";
  const bool ok = r.number(n, "d_view_m", "planner", Range{0.0, 1e4, true, false}, v.d_view_m) &&
                  r.number(n, "hfov_deg", "planner", Range{0.0, 180.0, true, true}, hfov_deg) &&
                  r.number(n, "vfov_deg", "planner", Range{0.0, 180.0, true, true}, vfov_deg) &&
                  r.number(n, "gamma_h", "planner", Range{0.0, 1.0, true, true}, v.gamma_h) &&
                  r.number(n, "gamma_v", "planner", Range{0.0, 1.0, true, true}, v.gamma_v) &&
                  r.integer(n, "horizon", "planner", 1, core::kMaxHorizon, horizon) &&
                  r.number(n, "camera_yaw_deg", "planner", Range{-180.0, 180.0}, cam_deg) &&
                  r.number(n, "face_span_m", "planner", Range{0.0, 1e3}, v.face_span_m) &&
                  r.boolean(n, "distance_at_ref", "planner", v.distance_at_ref) &&
                  r.boolean(n, "hov_at_level_distance", "planner", v.hov_at_level_distance) &&
                  r.boolean(n, "limit_image_shift", "planner", v.limit_image_shift) &&
                  r.choice(n, "rule", "planner", {"saflip", "paper"}, rule);
  v.rule = rule == "paper" ? core::StepRule::kPaper : core::StepRule::kSaflip;
  if (!n["face_span_m"] && n["d_view_m"]) {
    v.face_span_m = v.d_view_m;  // the default span is the viewing distance (about the image's width)
  }
  v.hfov_rad = core::deg_to_rad(hfov_deg);
  v.vfov_rad = core::deg_to_rad(vfov_deg);
  v.camera_yaw_rad = core::deg_to_rad(cam_deg);
  v.horizon = static_cast<std::uint32_t>(horizon);
  return ok;
}

bool read_filter(Reader& r, const YAML::Node& root, core::FilterParams& f) {
  const YAML::Node n = root["filter"];
  if (!n) {
    return true;
  }
  if (!r.map_keys(n, "filter",
                  {"mode", "margin_deg", "range_min_m", "range_max_m", "ground_band_m", "floor_slope_deg",
                   "floor_min_below_m", "ahead_deg", "deskew"})) {
    return false;
  }
  std::string mode = f.mode == core::FilterMode::kNone ? "none" : "cone";
  double margin_deg = core::rad_to_deg(f.margin_rad);
  double floor_deg = core::rad_to_deg(f.floor_slope_max_rad);
  double ahead_deg = core::rad_to_deg(f.ahead_rad);
  const bool ok = r.choice(n, "mode", "filter", {"none", "cone"}, mode) &&
                  r.number(n, "margin_deg", "filter", Range{0.0, 45.0}, margin_deg) &&
                  r.number(n, "range_min_m", "filter", Range{0.0, 1e4}, f.range_min_m) &&
                  r.number(n, "range_max_m", "filter", Range{0.0, 1e4, true, false}, f.range_max_m) &&
                  r.number(n, "ground_band_m", "filter", Range{0.0, 1e4}, f.ground_band_m) &&
                  r.number(n, "floor_slope_deg", "filter", Range{0.0, 90.0, false, true}, floor_deg) &&
                  r.number(n, "floor_min_below_m", "filter", Range{0.0, 1e3}, f.floor_min_below_m) &&
                  r.number(n, "ahead_deg", "filter", Range{0.0, 90.0}, ahead_deg) &&
                  r.boolean(n, "deskew", "filter", f.deskew);
  f.floor_slope_max_rad = core::deg_to_rad(floor_deg);
  f.mode = mode == "none" ? core::FilterMode::kNone : core::FilterMode::kCone;
  f.margin_rad = core::deg_to_rad(margin_deg);
  f.ahead_rad = core::deg_to_rad(ahead_deg);
  if (ok && !(f.range_min_m < f.range_max_m)) {
    return r.fail(n["range_max_m"] ? n["range_max_m"] : n, "filter.range_max_m",
                  "expected greater than filter.range_min_m (" + std::to_string(f.range_min_m) + ")");
  }
  return ok;
}

bool read_mission(Reader& r, const YAML::Node& root, core::MissionParams& m) {
  const YAML::Node n = root["mission"];
  if (!n) {
    return true;
  }
  if (!r.map_keys(n, "mission", {"locality_radius_m", "return_tolerance_m", "on_no_surface"})) {
    return false;
  }
  std::string action = m.on_no_surface == core::NoSurfaceAction::kReturn ? "return" : "hold_then_resume";
  const bool ok = r.number(n, "locality_radius_m", "mission", Range{0.0, 1e4}, m.locality_radius_m) &&
                  r.number(n, "return_tolerance_m", "mission", Range{0.0, 1e4, true, false}, m.return_tolerance_m) &&
                  r.choice(n, "on_no_surface", "mission", {"hold_then_resume", "return"}, action);
  m.on_no_surface = action == "return" ? core::NoSurfaceAction::kReturn : core::NoSurfaceAction::kHoldThenResume;
  return ok;
}

bool read_seconds(Reader& r, const YAML::Node& n, const char* key, std::int64_t& out_ns) {
  double s = static_cast<double>(out_ns) / kNsPerS;
  if (!r.number(n, key, "safety", Range{0.0, 86'400.0, true, false}, s)) {
    return false;
  }
  out_ns = static_cast<std::int64_t>(std::llround(s * kNsPerS));
  return true;
}

bool read_safety(Reader& r, const YAML::Node& root, core::SafetyParams& s) {
  const YAML::Node n = root["safety"];
  if (!n) {
    return true;
  }
  if (!r.map_keys(
          n, "safety",
          {"clearance_min_m", "step_max_m", "lidar_max_age_s", "imu_max_age_s", "pose_max_age_s", "hold_timeout_s"})) {
    return false;
  }
  return r.number(n, "clearance_min_m", "safety", Range{0.0, 1e4, true, false}, s.clearance_min_m) &&
         r.number(n, "step_max_m", "safety", Range{0.0, 1e4, true, false}, s.step_max_m) &&
         read_seconds(r, n, "lidar_max_age_s", s.lidar_max_age_ns) &&
         read_seconds(r, n, "imu_max_age_s", s.imu_max_age_ns) &&
         read_seconds(r, n, "pose_max_age_s", s.pose_max_age_ns) &&
         read_seconds(r, n, "hold_timeout_s", s.hold_timeout_ns);
}

bool read_geofence(Reader& r, const YAML::Node& root, core::Geofence& g) {
  const YAML::Node n = root["geofence"];
  if (!n) {
    return true;
  }
  if (!r.map_keys(n, "geofence", {"polygon", "z_min_m", "z_max_m"})) {
    return false;
  }
  if (n["polygon"]) {
    std::vector<std::vector<double>> poly;
    if (!r.tuples(n, "polygon", "geofence", 2, 3, core::Geofence::kMaxVertices, poly)) {
      return false;
    }
    g.vertex_count = static_cast<std::uint32_t>(poly.size());
    for (std::size_t i = 0; i < poly.size(); ++i) {
      g.vertices_map_m[i] = Eigen::Vector2d(poly[i][0], poly[i][1]);
    }
  }
  if (!r.number(n, "z_min_m", "geofence", Range{-1e6, 1e6}, g.z_min_m) ||
      !r.number(n, "z_max_m", "geofence", Range{-1e6, 1e6}, g.z_max_m)) {
    return false;
  }
  if (!(g.z_min_m < g.z_max_m)) {
    return r.fail(n["z_max_m"] ? n["z_max_m"] : n, "geofence.z_max_m", "expected greater than geofence.z_min_m");
  }
  return true;
}

// `waypoints: {qgc_plan: FILE, origin: {lat_deg, lon_deg, alt_amsl_m}}`: the route drawn in
// QGroundControl, mapped to map about the origin (qgc_plan.hpp). FILE is relative to the mission file.
bool read_qgc_waypoints(Reader& r, const YAML::Node& n, const std::string& base_dir, core::MissionRoute& route) {
  if (!r.map_keys(n, "waypoints", {"qgc_plan", "origin"})) {
    return false;
  }
  const YAML::Node plan = n["qgc_plan"];
  if (!plan) {
    return r.fail_missing(n, "waypoints.qgc_plan", "the path of a QGroundControl .plan file");
  }
  if (!plan.IsScalar() || plan.Scalar().empty()) {
    return r.fail(plan, "waypoints.qgc_plan",
                  "expected the path of a QGroundControl .plan file, got " + Reader::describe(plan));
  }
  const YAML::Node o = n["origin"];
  if (!o) {
    return r.fail_missing(n, "waypoints.origin",
                          "{lat_deg, lon_deg, alt_amsl_m}: where map's (0, 0, 0) is, the autopilot's EKF origin");
  }
  if (!r.map_keys(o, "waypoints.origin", {"lat_deg", "lon_deg", "alt_amsl_m"})) {
    return false;
  }
  for (const char* key : {"lat_deg", "lon_deg", "alt_amsl_m"}) {
    if (!o[key]) {
      return r.fail_missing(o, std::string("waypoints.origin.") + key, "a number (the origin needs all three)");
    }
  }
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  config::Geodetic origin;
  if (!r.number(o, "lat_deg", "waypoints.origin", Range{-90.0, 90.0}, lat_deg) ||
      !r.number(o, "lon_deg", "waypoints.origin", Range{-180.0, 180.0}, lon_deg) ||
      !r.number(o, "alt_amsl_m", "waypoints.origin", Range{-2000.0, 10000.0}, origin.h_m)) {
    return false;
  }
  origin.lat_rad = core::deg_to_rad(lat_deg);
  origin.lon_rad = core::deg_to_rad(lon_deg);
  std::string error;
  if (!load_qgc_plan(detail::resolve_path(base_dir, plan.Scalar()), origin, route, error)) {
    return r.fail(plan, "waypoints.qgc_plan", error);
  }
  return true;
}

bool read_waypoints(Reader& r, const YAML::Node& root, bool required, const std::string& base_dir,
                    core::MissionRoute& route) {
  if (!root["waypoints"]) {
    return !required || r.fail_missing(root, "waypoints",
                                       "a list of 1..256 [x, y, z] waypoints in map, metres, or {qgc_plan, origin}");
  }
  if (root["waypoints"].IsMap()) {
    return read_qgc_waypoints(r, root["waypoints"], base_dir, route);
  }
  std::vector<std::vector<double>> w;
  if (!r.tuples(root, "waypoints", "", 3, 1, core::MissionRoute::kMaxWaypoints, w)) {
    return false;
  }
  route.count = 0;
  for (const auto& p : w) {
    route.add(Eigen::Vector3d(p[0], p[1], p[2]));
  }
  return true;
}

bool read_all(Reader& r, const YAML::Node& root, bool waypoints_required, const std::string& base_dir, MissionFile& out,
              std::span<const char* const> extra_keys = {}) {
  std::vector<const char*> keys{"version", "planner", "filter", "mission", "safety", "geofence", "waypoints"};
  keys.insert(keys.end(), extra_keys.begin(), extra_keys.end());
  if (!r.map_keys(root, "", keys)) {
    return false;
  }
  if (!root["version"]) {
    return r.fail_missing(root, "version", "version: " + std::to_string(kFileVersion));
  }
  std::int64_t version = 0;
  if (!r.integer(root, "version", "", kFileVersion, kFileVersion, version)) {
    return false;
  }
  core::PlannerParams& p = out.params;
  if (!read_planner(r, root, p.view) || !read_filter(r, root, p.filter) || !read_mission(r, root, p.mission) ||
      !read_safety(r, root, p.safety) || !read_geofence(r, root, p.safety.geofence) ||
      !read_waypoints(r, root, waypoints_required, base_dir, out.route)) {
    return false;
  }
  // Relations between sections.
  if (!(p.view.d_view_m > p.safety.clearance_min_m)) {
    const YAML::Node at = root["planner"] && root["planner"]["d_view_m"] ? root["planner"]["d_view_m"] : root;
    std::ostringstream msg;
    msg << "expected d_view_m greater than safety.clearance_min_m (" << p.safety.clearance_min_m << "), got "
        << p.view.d_view_m;
    return r.fail(at, "planner.d_view_m", msg.str());
  }
  const double half_h_deg = core::rad_to_deg(p.view.hfov_rad / 2.0 + p.filter.margin_rad);
  const double half_v_deg = core::rad_to_deg(p.view.vfov_rad / 2.0 + p.filter.margin_rad);
  if (!(half_h_deg < 90.0) || !(half_v_deg < 90.0)) {
    return r.fail(root["filter"] ? root["filter"] : root, "filter.margin_deg",
                  "expected half field of view + margin below 90 deg (the cone must face forward)");
  }
  if (core::check(p) != core::ParamsCheck::kOk) {  // belt and braces: core's own view
    return r.fail(root, "(parameters)", core::to_string(core::check(p)));
  }
  return true;
}

bool parse(const std::string& text, const std::string& name, bool waypoints_required, MissionFile& out,
           std::string& error) {
  Reader r(name);
  MissionFile parsed;
  const bool ok = catching_yaml_errors(name, error, [&] {
    const YAML::Node root = YAML::Load(text);
    if (!read_all(r, root, waypoints_required, std::filesystem::path(name).parent_path().string(), parsed)) {
      error = r.error();
      return false;
    }
    return true;
  });
  if (ok) {
    out = parsed;
  }
  return ok;
}

bool read_file(const std::string& path, std::string& text, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open the file";
    return false;
  }
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) {
    error = path + ": cannot read the file";
    return false;
  }
  text = s.str();
  return true;
}

}  // namespace

bool read_mission_document(detail::Reader& reader, const YAML::Node& root, std::span<const char* const> extra_keys,
                           const std::string& base_dir, MissionFile& out) {
  MissionFile parsed;
  if (!read_all(reader, root, true, base_dir, parsed, extra_keys)) {
    return false;
  }
  out = parsed;
  return true;
}

bool read_file_text(const std::string& path, std::string& text, std::string& error) {
  return read_file(path, text, error);
}

bool parse_planner_params(const std::string& yaml_text, const std::string& name, core::PlannerParams& out,
                          std::string& error) {
  MissionFile f;
  if (!parse(yaml_text, name, false, f, error)) {
    return false;
  }
  out = f.params;
  return true;
}

bool parse_mission(const std::string& yaml_text, const std::string& name, MissionFile& out, std::string& error) {
  return parse(yaml_text, name, true, out, error);
}

bool load_planner_params(const std::string& path, core::PlannerParams& out, std::string& error) {
  std::string text;
  return read_file(path, text, error) && parse_planner_params(text, path, out, error);
}

bool load_mission(const std::string& path, MissionFile& out, std::string& error) {
  std::string text;
  return read_file(path, text, error) && parse_mission(text, path, out, error);
}

}  // namespace saflip::config
