#include "saflip/camera/extrinsics_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <vector>

#include "saflip/config/yaml_reader.hpp"
#include "yaml_file.hpp"

namespace saflip::camera {
namespace {

using config::detail::Reader;
using detail::read_matrix;

// A rigid transform: what the tool writes has ten significant digits, so 1e-6 separates a
// rounded rotation from a matrix that is not one (a scale, a shear, a typing error).
constexpr double kRigidTolerance = 1e-6;

bool read_transform(Reader& r, const YAML::Node& root, const char* key, Eigen::Isometry3d& out) {
  std::vector<double> d;
  if (!read_matrix(r, root, key, 4, 4, 4, d)) {
    return false;
  }
  Eigen::Matrix4d m;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      m(i, j) = d[(static_cast<std::size_t>(i) * 4) + static_cast<std::size_t>(j)];
    }
  }
  const Eigen::Vector4d last(0, 0, 0, 1);
  if ((m.row(3).transpose() - last).cwiseAbs().maxCoeff() > kRigidTolerance) {
    return r.fail(root[key], key, "expected a rigid transform: last row 0 0 0 1");
  }
  const Eigen::Matrix3d rot = m.topLeftCorner<3, 3>();
  if ((rot.transpose() * rot - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > kRigidTolerance ||
      rot.determinant() <= 0.0) {
    return r.fail(root[key], key, "expected a rigid transform: the upper-left 3 x 3 a rotation (orthonormal, det +1)");
  }
  out.matrix() = m;
  return true;
}

bool parse_root(const YAML::Node& root, Reader& r, ExtrinsicsFile& out) {
  if (!root.IsMap()) {
    return r.fail(root, "(top level)",
                  "expected the map saflip-calib lidar-camera writes, got " + Reader::describe(root));
  }
  if (!r.map_keys(root, "",
                  {"version", "T_camera_lidar", "T_camera_lidar_definition", "T_base_camera", "T_base_lidar", "std_dev",
                   "rms_m", "normal_spread", "pairs", "images_without_board"})) {
    return false;
  }
  std::int64_t version = 0;
  if (!root["version"]) {
    return r.fail_missing(root, "version", "version: 1");
  }
  if (!r.integer(root, "version", "", 1, 1, version)) {
    return false;
  }
  ExtrinsicsFile e;
  if (!read_transform(r, root, "T_camera_lidar", e.T_camera_lidar)) {
    return false;
  }
  if (root["T_base_camera"] || root["T_base_lidar"]) {
    if (!read_transform(r, root, "T_base_camera", e.T_base_camera) ||
        !read_transform(r, root, "T_base_lidar", e.T_base_lidar)) {
      return false;
    }
    // The three must agree: T_base_lidar = T_base_camera * T_camera_lidar (1 mm, 1e-5 rad).
    const Eigen::Matrix4d diff = (e.T_base_camera * e.T_camera_lidar).matrix() - e.T_base_lidar.matrix();
    if (diff.topRightCorner<3, 1>().norm() > 1e-3 || diff.topLeftCorner<3, 3>().cwiseAbs().maxCoeff() > 1e-5) {
      return r.fail(root["T_base_lidar"], "T_base_lidar",
                    "expected T_base_camera * T_camera_lidar (the file's transforms disagree: edited by hand?)");
    }
    e.has_T_base_camera = true;
    e.has_T_base_lidar = true;
  }
  out = e;
  return true;
}

}  // namespace

bool parse_extrinsics_file(const std::string& text, const std::string& source, ExtrinsicsFile& out,
                           std::string& error) {
  return detail::parse_document(text, source, error,
                                [&](const YAML::Node& root, Reader& r) { return parse_root(root, r, out); });
}

bool read_extrinsics_file(const std::string& path, ExtrinsicsFile& out, std::string& error) {
  std::string text;
  return detail::read_whole_file(path, "extrinsics file", text, error) && parse_extrinsics_file(text, path, out, error);
}

}  // namespace saflip::camera
