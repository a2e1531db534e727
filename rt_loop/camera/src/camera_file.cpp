#include "saflip/camera/camera_file.hpp"

#include <yaml-cpp/yaml.h>

#include <vector>

#include "saflip/config/yaml_reader.hpp"
#include "yaml_file.hpp"

namespace saflip::camera {
namespace {

using config::detail::Range;
using config::detail::Reader;
using detail::read_matrix;

bool parse_root(const YAML::Node& root, Reader& r, CameraFile& out) {
  if (!root.IsMap()) {
    return r.fail(root, "(top level)", "expected a ROS camera_info map, got " + Reader::describe(root));
  }
  if (!r.map_keys(root, "",
                  {"image_width", "image_height", "camera_name", "camera_matrix", "distortion_model",
                   "distortion_coefficients", "rectification_matrix", "projection_matrix", "saflip"})) {
    return false;
  }
  CameraFile c;
  std::int64_t w = -1;
  std::int64_t h = -1;
  if (!r.integer(root, "image_width", "", 1, 100000, w) || !r.integer(root, "image_height", "", 1, 100000, h)) {
    return false;
  }
  if (w < 0) {
    return r.fail_missing(root, "image_width", "an integer in [1, 100000]");
  }
  if (h < 0) {
    return r.fail_missing(root, "image_height", "an integer in [1, 100000]");
  }
  c.intrinsics.width_px = static_cast<int>(w);
  c.intrinsics.height_px = static_cast<int>(h);
  if (const YAML::Node name = root["camera_name"]) {
    if (!name.IsScalar()) {
      return r.fail(name, "camera_name", "expected a string, got " + Reader::describe(name));
    }
    c.camera_name = name.Scalar();
  }
  std::vector<double> k;
  if (!read_matrix(r, root, "camera_matrix", 3, 3, 3, k)) {
    return false;
  }
  if (!(k[0] > 0.0 && k[4] > 0.0) || k[1] != 0.0 || k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) {
    return r.fail(root["camera_matrix"], "camera_matrix",
                  "expected [fx, 0, cx, 0, fy, cy, 0, 0, 1] with fx, fy > 0 (no skew)");
  }
  c.intrinsics.fx = k[0];
  c.intrinsics.fy = k[4];
  c.intrinsics.cx = k[2];
  c.intrinsics.cy = k[5];
  std::string model;
  if (!r.choice(root, "distortion_model", "", {"plumb_bob", "equidistant"}, model)) {
    return false;
  }
  if (model.empty()) {
    return r.fail_missing(root, "distortion_model", "plumb_bob or equidistant");
  }
  std::vector<double> d;
  if (model == "plumb_bob") {
    c.intrinsics.model = Model::kPinholeRadtan;
    if (!read_matrix(r, root, "distortion_coefficients", 1, 4, 5, d)) {
      return false;
    }
  } else {
    c.intrinsics.model = Model::kFisheye;
    if (!read_matrix(r, root, "distortion_coefficients", 1, 4, 4, d)) {
      return false;
    }
  }
  for (std::size_t i = 0; i < d.size(); ++i) {
    c.intrinsics.dist[i] = d[i];
  }
  std::vector<double> unused;
  if (root["rectification_matrix"] && !read_matrix(r, root, "rectification_matrix", 3, 3, 3, unused)) {
    return false;
  }
  if (root["projection_matrix"] && !read_matrix(r, root, "projection_matrix", 3, 4, 4, unused)) {
    return false;
  }
  if (const YAML::Node s = root["saflip"]) {
    if (!s.IsMap()) {
      return r.fail(s, "saflip", "expected a map, got " + Reader::describe(s));
    }
    c.has_saflip_section = true;
    std::string status;
    if (!r.choice(s, "status", "saflip", {"ok", "failed"}, status)) {
      return false;
    }
    if (status == "failed") {
      return r.fail(s["status"], "saflip.status",
                    "this calibration failed its quality gates (see saflip.failed_reasons); recalibrate before use");
    }
    if (!r.number(s, "rms_px", "saflip", Range{0.0, 1e6}, c.rms_px)) {
      return false;
    }
  }
  c.fov = field_of_view(c.intrinsics);
  out = std::move(c);
  return true;
}

}  // namespace

bool parse_camera_file(const std::string& text, const std::string& source, CameraFile& out, std::string& error) {
  return detail::parse_document(text, source, error,
                                [&](const YAML::Node& root, Reader& r) { return parse_root(root, r, out); });
}

bool read_camera_file(const std::string& path, CameraFile& out, std::string& error) {
  std::string text;
  return detail::read_whole_file(path, "camera file", text, error) && parse_camera_file(text, path, out, error);
}

PlannerFov planner_fov(const CameraFile& cam) {
  PlannerFov p;
  if (cam.fov.raw_valid) {
    p.hfov_deg = cam.fov.hfov_raw_deg;
    p.vfov_deg = cam.fov.vfov_raw_deg;
  } else {
    p.hfov_deg = cam.fov.hfov_pinhole_deg;
    p.vfov_deg = cam.fov.vfov_pinhole_deg;
    p.used_raw = false;
  }
  return p;
}

}  // namespace saflip::camera
