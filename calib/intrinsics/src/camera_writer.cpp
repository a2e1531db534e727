#include "saflip/calib/camera_writer.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>

namespace saflip::calib {
namespace {

void matrix(YAML::Emitter& e, const char* key, int rows, int cols, const std::vector<double>& data) {
  e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "rows" << YAML::Value << rows << YAML::Key << "cols" << YAML::Value << cols;
  e << YAML::Key << "data" << YAML::Value << YAML::Flow << data;
  e << YAML::EndMap;
}

}  // namespace

std::string camera_yaml(const CalibrationRecord& rec) {
  const camera::Intrinsics& c = rec.result.camera;
  const bool fisheye = c.model == camera::Model::kFisheye;
  YAML::Emitter e;
  e.SetDoublePrecision(12);
  e << YAML::BeginMap;
  e << YAML::Key << "image_width" << YAML::Value << c.width_px;
  e << YAML::Key << "image_height" << YAML::Value << c.height_px;
  e << YAML::Key << "camera_name" << YAML::Value << rec.camera_name;
  matrix(e, "camera_matrix", 3, 3, {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1});
  e << YAML::Key << "distortion_model" << YAML::Value << (fisheye ? "equidistant" : "plumb_bob");
  if (fisheye) {
    matrix(e, "distortion_coefficients", 1, 4, {c.dist[0], c.dist[1], c.dist[2], c.dist[3]});
  } else {
    matrix(e, "distortion_coefficients", 1, 5, {c.dist[0], c.dist[1], c.dist[2], c.dist[3], c.dist[4]});
  }
  matrix(e, "rectification_matrix", 3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  matrix(e, "projection_matrix", 3, 4, {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0});

  const Quality& q = rec.quality;
  const camera::FieldOfView fov = camera::field_of_view(c);
  e << YAML::Key << "saflip" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "version" << YAML::Value << 1;
  e << YAML::Key << "status" << YAML::Value << (q.failed.empty() ? "ok" : "failed");
  e << YAML::Key << "failed_reasons" << YAML::Value << YAML::BeginSeq;
  for (const auto& f : q.failed) {
    e << f;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "warnings" << YAML::Value << YAML::BeginSeq;
  for (const auto& w : q.warnings) {
    e << w;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "model" << YAML::Value << model_name(rec.options);
  e << YAML::Key << "fixed" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  if (rec.options.fix_aspect_ratio) {
    e << "aspect_ratio";
  }
  if (rec.options.fix_principal_point) {
    e << "principal_point";
  }
  if (rec.options.fix_k3) {
    e << "k3";
  }
  e << YAML::EndSeq;
  e << YAML::Key << "fov" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "hfov_raw_deg" << YAML::Value << fov.hfov_raw_deg;
  e << YAML::Key << "vfov_raw_deg" << YAML::Value << fov.vfov_raw_deg;
  e << YAML::Key << "raw_definition" << YAML::Value
    << "angle between the rays through the raw image's opposite edges on the lines through the principal point, "
       "through the distortion: what the camera sees (the planner uses these)";
  e << YAML::Key << "hfov_pinhole_deg" << YAML::Value << fov.hfov_pinhole_deg;
  e << YAML::Key << "vfov_pinhole_deg" << YAML::Value << fov.vfov_pinhole_deg;
  e << YAML::Key << "pinhole_definition" << YAML::Value
    << "2 atan(w / 2 fx), 2 atan(h / 2 fy): right only for an image undistorted with the same camera matrix";
  e << YAML::EndMap;
  e << YAML::Key << "rms_px" << YAML::Value << rec.result.rms_px;
  e << YAML::Key << "median_view_rms_px" << YAML::Value << q.median_view_rms_px;
  e << YAML::Key << "views_used" << YAML::Value << rec.used.views.size();
  e << YAML::Key << "corners_used" << YAML::Value << rec.result.corners;
  e << YAML::Key << "corner_outliers" << YAML::Value << q.corner_outliers;
  e << YAML::Key << "std_dev" << YAML::Value << YAML::BeginMap;
  if (rec.result.covariance_ok) {
    const auto names = parameter_names(c.model);
    for (std::size_t a = 0; a < 9; ++a) {
      if (rec.result.is_free[a] || (a == 1 && rec.options.fix_aspect_ratio)) {
        e << YAML::Key << names[a] << YAML::Value << rec.result.std_dev[a];
      }
    }
  }
  e << YAML::EndMap;
  e << YAML::Key << "std_dev_definition" << YAML::Value
    << "1 sigma from Ceres' covariance scaled by the residual variance per residual (OpenCV's calibrateCamera "
       "divides per point and reports about 1.4x more)";
  e << YAML::Key << "projection_std_px" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "centre" << YAML::Value << q.projection.centre_px;
  e << YAML::Key << "corners_max" << YAML::Value << q.projection.corners_max_px;
  e << YAML::Key << "max" << YAML::Value << q.projection.max_px;
  e << YAML::Key << "grid" << YAML::Value << YAML::Flow << YAML::BeginSeq << q.projection.rows << q.projection.cols
    << YAML::EndSeq;
  e << YAML::Key << "sigma_px" << YAML::Value << YAML::Flow << q.projection.sigma_px;
  e << YAML::EndMap;
  e << YAML::Key << "coverage" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "grid" << YAML::Value << YAML::Flow << YAML::BeginSeq << rec.gates.coverage_cols
    << rec.gates.coverage_rows << YAML::EndSeq;
  e << YAML::Key << "fraction" << YAML::Value << q.coverage;
  e << YAML::Key << "corner_counts" << YAML::Value << YAML::Flow << q.coverage_counts;
  e << YAML::EndMap;
  e << YAML::Key << "gates" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "max_rms_px" << YAML::Value << rec.gates.max_rms_px;
  e << YAML::Key << "min_coverage" << YAML::Value << rec.gates.min_coverage;
  e << YAML::Key << "min_views" << YAML::Value << rec.gates.min_views;
  e << YAML::Key << "min_tilt_deg" << YAML::Value << rec.gates.min_tilt_deg;
  e << YAML::Key << "min_tilted_views" << YAML::Value << rec.gates.min_tilted_views;
  e << YAML::Key << "min_tilt_axis_spread_deg" << YAML::Value << rec.gates.min_tilt_axis_spread_deg;
  e << YAML::Key << "outlier_ratio" << YAML::Value << rec.gates.outlier_ratio;
  e << YAML::EndMap;
  e << YAML::Key << "tilted_views" << YAML::Value << q.tilted_views;
  e << YAML::Key << "tilt_axis_spread_deg" << YAML::Value << q.tilt_axis_spread_deg;
  e << YAML::Key << "outliers" << YAML::Value << YAML::BeginSeq;
  for (int i : q.outlier_views) {
    e << rec.used.views[static_cast<std::size_t>(i)].image;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "dropped_outliers" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < rec.dropped_outliers.size(); ++i) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "image" << YAML::Value << rec.dropped_outliers[i] << YAML::Key
      << "rms_px" << YAML::Value << rec.dropped_outlier_rms_px[i] << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "images_without_board" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : rec.images_without_board) {
    e << s;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "views" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < rec.used.views.size(); ++i) {
    const ViewQuality& v = q.views[i];
    e << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "image" << YAML::Value << rec.used.views[i].image;
    e << YAML::Key << "rms_px" << YAML::Value << v.rms_px;
    e << YAML::Key << "tilt_deg" << YAML::Value << v.tilt_deg;
    e << YAML::Key << "distance_m" << YAML::Value << v.distance_m;
    e << YAML::Key << "outlier" << YAML::Value << v.outlier;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "solver" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "initial_guess" << YAML::Value
    << (rec.result.initial.full ? "Zhang closed form" : "Zhang closed form, principal point at the image centre");
  e << YAML::Key << "iterations" << YAML::Value << rec.result.iterations;
  e << YAML::Key << "converged" << YAML::Value << rec.result.converged;
  e << YAML::EndMap;
  e << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

bool write_camera_file(const std::string& path, const CalibrationRecord& rec, std::string& error) {
  std::ofstream out(path);
  if (!out) {
    error = path + ": cannot write the camera file";
    return false;
  }
  out << camera_yaml(rec);
  out.flush();
  if (!out) {
    error = path + ": writing the camera file failed";
    return false;
  }
  return true;
}

}  // namespace saflip::calib
