#pragma once
// Reader of the extrinsics file `saflip-calib lidar-camera` writes (issue 12): T_camera_lidar
// (p_camera = T_camera_lidar * p_lidar, camera frame as OpenCV's: x right, y down, z forward) and,
// when the camera's mount was given to the tool, T_base_camera and T_base_lidar (base_link, FLU).
// Each is a ROS-style matrix {rows: 4, cols: 4, data: [16 numbers, row-major]}; the other keys
// the tool writes (standard deviations, per-pair residuals) are accepted and not read.
// Host and start-up code: allocates, reads the file once; never on the real-time path.

#include <Eigen/Geometry>

#include <string>

namespace saflip::camera {

struct ExtrinsicsFile {
  Eigen::Isometry3d T_camera_lidar = Eigen::Isometry3d::Identity();
  bool has_T_base_lidar = false;
  Eigen::Isometry3d T_base_lidar = Eigen::Isometry3d::Identity();
  bool has_T_base_camera = false;
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
};

/// Reads and validates `path`: every matrix 4 x 4 of finite numbers, last row 0 0 0 1, rotation
/// orthonormal with determinant +1 (within 1e-6: the tool writes ten digits). On failure `error`
/// names the file, line and key and what was expected. O(file size).
bool read_extrinsics_file(const std::string& path, ExtrinsicsFile& out, std::string& error);
/// Same, from text already in memory; `source` names it in messages.
bool parse_extrinsics_file(const std::string& text, const std::string& source, ExtrinsicsFile& out, std::string& error);

}  // namespace saflip::camera
