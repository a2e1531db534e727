#pragma once
// Reader of camera files (DESIGN 8): a ROS camera_info YAML (image_width, image_height,
// camera_name, camera_matrix, distortion_model, distortion_coefficients, rectification_matrix,
// projection_matrix) optionally followed by the `saflip:` section saflip-calib writes. Files from
// ROS's camera_calibration (no saflip section) are read too. Host and start-up code: allocates,
// reads the file once; never on the real-time path.

#include <string>

#include "saflip/camera/camera_model.hpp"

namespace saflip::camera {

struct CameraFile {
  std::string camera_name;
  Intrinsics intrinsics;
  /// Computed from the intrinsics (never trusted from the file's saflip section).
  FieldOfView fov;
  bool has_saflip_section = false;
  double rms_px = -1.0;  ///< saflip.rms_px when present
};

/// Reads and validates `path`. A calibration saflip-calib marked failed (saflip.status: failed) is
/// refused: its figures must not reach a planner. On failure `error` names the file, key and what
/// was expected. O(file size).
bool read_camera_file(const std::string& path, CameraFile& out, std::string& error);

/// Same, from text already in memory; `source` names it in messages.
bool parse_camera_file(const std::string& text, const std::string& source, CameraFile& out, std::string& error);

/// The field of view the planner's footprint and overlap equations take: the raw image's, through
/// the distortion (the image the camera takes is the raw one; the pinhole formula understates a
/// barrel-distorted lens by several degrees). Falls back to the pinhole figure only when the raw
/// edge rays cannot be computed (`used_raw` false then).
struct PlannerFov {
  double hfov_deg = 0.0;
  double vfov_deg = 0.0;
  bool used_raw = true;
};
PlannerFov planner_fov(const CameraFile& cam);

}  // namespace saflip::camera
