#pragma once
// `saflip sim calib-data`: camera-LiDAR calibration pairs with known truth (issue 12). Each pose
// of a chessboard on a stand (floating: no stand in the mesh) gives NAME.png, the board rendered
// through the camera model (board_image.hpp), and NAME.pcd, the scene (board, ground, a back wall)
// ray-cast along the VLP-16's 16 beams (its vertical angle table, 0.2 degree azimuth steps at
// 600 rpm, ranges quantised to its 2 mm) with Gaussian range noise. DIR/camera.yaml holds the
// camera and DIR/truth.yaml the true T_camera_lidar and every board pose. Host code: allocates,
// writes files.

#include <Eigen/Geometry>
#include <cstdint>
#include <string>

#include "saflip/camera/camera_model.hpp"
#include "saflip/sim/calib_data/board_image.hpp"

namespace saflip::sim {

struct CalibDataOptions {
  std::string output_dir;
  int poses = 12;
  std::uint64_t seed = 1;
  double range_noise_m = 0.01;   ///< 1 sigma
  double corner_noise_px = 0.2;  ///< image noise is set so detected corners scatter about this much
  bool fixed_attitude = false;   ///< every board at the same attitude (a degenerate set, for tests)
  BoardTarget board{8, 6, 0.1, 0.1};
};

/// The camera the data is rendered with (a 640x480 lens like OpenCV's left camera) and the true
/// extrinsic (camera about 10 cm below the LiDAR, turned by a degree or two).
camera::Intrinsics calib_data_camera();
Eigen::Isometry3d calib_data_T_camera_lidar();

/// Writes the pairs, camera.yaml and truth.yaml. False with a message naming the file.
bool write_calib_data(const CalibDataOptions& opt, std::string& error);

}  // namespace saflip::sim
