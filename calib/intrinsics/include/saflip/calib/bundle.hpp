#pragma once
// The intrinsics solve: Zhang's closed form, then one Ceres bundle adjustment of the intrinsics and
// every view's pose (rotation on ceres::QuaternionManifold), then Ceres' covariance for the
// standard deviations. Host code: allocates; O(views * corners) per iteration.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "saflip/calib/board.hpp"
#include "saflip/calib/zhang.hpp"
#include "saflip/camera/camera_model.hpp"

namespace saflip::calib {

/// Which parameters are free. Models: pinhole-radtan with 0, 2 (k1, k2), 4 (+ p1, p2) or 5
/// (+ k3, OpenCV's default) coefficients; fisheye with 0..4 (k1..k4).
struct SolveOptions {
  camera::Model model = camera::Model::kPinholeRadtan;
  int distortion_count = 5;
  bool fix_aspect_ratio = false;     ///< fy = fx (OpenCV's CALIB_FIX_ASPECT_RATIO with no guess)
  bool fix_principal_point = false;  ///< at the image centre (CALIB_FIX_PRINCIPAL_POINT)
  bool fix_k3 = false;               ///< k3 = 0 (CALIB_FIX_K3); same as 4 coefficients
  bool covariance = true;            ///< compute the standard deviations (Ceres' covariance)
  int max_iterations = 100;
  int threads = 1;
};

/// Parses "pinhole-radtan5|pinhole-radtan4|pinhole-radtan2|pinhole|fisheye" into model and count.
bool parse_model(const std::string& text, SolveOptions& opt, std::string& error);
/// The inverse, for files and reports.
std::string model_name(const SolveOptions& opt);

/// Names of the 9 ambient intrinsic parameters in order: fx fy cx cy then the 5 coefficient slots
/// (k1 k2 p1 p2 k3 or k1 k2 k3 k4 -).
std::array<const char*, 9> parameter_names(camera::Model m);

struct SolveResult {
  camera::Intrinsics camera;
  ZhangGuess initial;                                     ///< the closed-form start
  std::vector<ViewPose> poses;                            ///< one per view
  std::vector<std::vector<Eigen::Vector2d>> residual_px;  ///< per view, per corner: projected - detected
  std::vector<double> view_rms_px;                        ///< sqrt(mean |r|^2) per view (OpenCV's per-view error)
  double rms_px = 0.0;                                    ///< sqrt(sum |r|^2 / corners) (OpenCV's RMS)
  int corners = 0;
  int free_parameters = 0;
  int iterations = 0;
  bool converged = false;
  std::string solver_report;  ///< Ceres' one-line summary
  /// Covariance of the 9 ambient intrinsics (fixed ones zero), scaled by the residual variance
  /// sigma^2 = |r|^2 / (residuals - free parameters). Valid when `covariance_ok`.
  Eigen::Matrix<double, 9, 9> covariance = Eigen::Matrix<double, 9, 9>::Zero();
  bool covariance_ok = false;
  std::array<double, 9> std_dev{};  ///< sqrt of the covariance's diagonal
  std::array<bool, 9> is_free{};
};

/// Solves the intrinsics from every view of `set`. False (with `error`) when the closed form
/// finds no camera (degenerate views) or Ceres fails.
bool solve_intrinsics(const CornerSet& set, const SolveOptions& opt, SolveResult& out, std::string& error);

/// The camera of the 9 ambient parameters, as `solve_intrinsics` maps them (fy = fx with a fixed
/// aspect ratio).
camera::Intrinsics camera_from_parameters(const camera::Intrinsics& base, const SolveOptions& opt,
                                          const std::array<double, 9>& p);

}  // namespace saflip::calib

namespace saflip::calib {

/// Reprojection of `set` through a fixed camera: every view's pose alone is solved (homography of
/// the undistorted corners, then Ceres), the residuals filled in as by `solve_intrinsics` (the
/// covariance is not computed). For `saflip-calib check` on images a calibration did not see.
bool reproject_with_camera(const CornerSet& set, const camera::Intrinsics& cam, SolveResult& out, std::string& error);

}  // namespace saflip::calib
