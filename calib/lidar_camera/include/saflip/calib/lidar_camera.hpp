#pragma once
// Camera-LiDAR extrinsic calibration from chessboard poses (issue 12). Per pose: the board's
// plane in the camera from its corners (PnP through the camera model), and the board's points in
// the LiDAR scan, found automatically: the planes RANSAC finds in a region, the first whose
// inliers form a patch of the board's size. Then T_camera_lidar by Ceres, point-to-plane with a
// Huber loss, started from the closed form (normals aligned by Kabsch, translation by least
// squares on the plane offsets). Host code: allocates; O(pairs x points) per iteration.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "saflip/calib/board.hpp"
#include "saflip/camera/camera_model.hpp"

namespace saflip::calib {

/// A plane n . x = d (n unit, pointing away from the sensor: d > 0).
struct Plane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double d = 0.0;
};

struct SegmentOptions {
  Eigen::Vector3d region_min_m{0.3, -10.0, -3.0};  ///< LiDAR-frame box the board is searched in
  Eigen::Vector3d region_max_m{10.0, 10.0, 3.0};
  double inlier_m = 0.03;  ///< RANSAC distance (3 sigma of a VLP-16's 1 cm)
  int iterations = 400;
  int max_planes = 6;              ///< planes tried before giving up
  double size_tolerance_m = 0.12;  ///< the patch may exceed the board by this (beam footprint, noise)
  double min_fill = 0.35;          ///< the patch must span this fraction of the board's width and height
  double patch_cell_m = 0.2;       ///< points in touching cells of this size form one patch (beam gaps included)
  std::uint64_t seed = 1;
};

/// The board's points in one scan. False (with `why`) when no plane of the board's size is found.
bool find_board_points(const std::vector<Eigen::Vector3f>& scan, double board_w_m, double board_h_m,
                       const SegmentOptions& opt, std::vector<Eigen::Vector3d>& board_pts, Plane& plane,
                       std::string& why);

/// Least-squares plane through points (PCA), its normal pointing away from the origin.
Plane fit_plane(const std::vector<Eigen::Vector3d>& pts);

struct PairObservation {
  std::string name;
  Plane camera_plane;                      ///< in the camera frame, from PnP
  double camera_rms_px = 0.0;              ///< PnP reprojection RMS
  std::vector<Eigen::Vector3d> lidar_pts;  ///< the board's points, LiDAR frame
  Plane lidar_plane;
};

struct ExtrinsicResult {
  Eigen::Isometry3d T_camera_lidar = Eigen::Isometry3d::Identity();
  double rms_m = 0.0;                                                 ///< point-to-plane RMS over all pairs
  std::vector<double> pair_rms_m;                                     ///< per pair
  Eigen::Vector3d rotation_std_deg = Eigen::Vector3d::Zero();         ///< jackknife over pairs, about camera x, y, z
  Eigen::Vector3d translation_std_m = Eigen::Vector3d::Zero();        ///< jackknife over pairs
  Eigen::Vector3d rotation_std_points_deg = Eigen::Vector3d::Zero();  ///< Ceres covariance (per point: optimistic)
  Eigen::Vector3d translation_std_points_m = Eigen::Vector3d::Zero();
  double normal_spread = 0.0;  ///< lambda_min(sum n n^T) / pairs: 0 for parallel boards
};

/// lambda_min(sum n n^T) / N over the camera-frame normals: how far from parallel the boards are.
double normal_spread(const std::vector<PairObservation>& pairs);

/// Refuses (false, with `error`) fewer than three pairs or boards too close to parallel
/// (normal_spread < min_spread); then solves. O(pairs^2 x points) with the jackknife.
bool solve_extrinsic(const std::vector<PairObservation>& pairs, double min_spread, ExtrinsicResult& out,
                     std::string& error);

}  // namespace saflip::calib
