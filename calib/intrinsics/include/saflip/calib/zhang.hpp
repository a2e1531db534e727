#pragma once
// Zhang's closed-form calibration from planar views (Z. Zhang, "A flexible new technique for camera
// calibration", IEEE TPAMI 22(11), 2000): one homography per view, the image of the absolute conic
// from their constraints, then every view's pose. Lens distortion is ignored here: this is the
// initial guess the bundle adjustment starts from. Host code: allocates; O(views * corners).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "saflip/calib/board.hpp"

namespace saflip::calib {

/// Plane-to-image homography (board (X, Y, 1) to pixel), by the normalised DLT. False when the
/// points are degenerate.
bool board_homography(const BoardSpec& board, const std::vector<Eigen::Vector2d>& px, Eigen::Matrix3d& H);

/// A view's pose: camera-frame point = q * board point + t.
struct ViewPose {
  Eigen::Quaterniond q_camera_board = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t_camera_board = Eigen::Vector3d::Zero();
};

struct ZhangGuess {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  /// true: the full closed form (principal point estimated); false: the principal point was held
  /// at the image centre (asked for, or the full form gave no valid camera - too few or too
  /// similar views).
  bool full = false;
  std::vector<ViewPose> poses;  ///< one per view, from its homography and K
};

/// `principal_point` non-null: hold the principal point there (fix-principal-point option).
bool zhang_initial_guess(const CornerSet& set, bool fix_aspect_ratio, const Eigen::Vector2d* principal_point,
                         ZhangGuess& out);

/// Pose of a plane from its homography and K (Zhang's section 3.1), the rotation made orthonormal.
ViewPose pose_from_homography(const Eigen::Matrix3d& K, const Eigen::Matrix3d& H);

}  // namespace saflip::calib
