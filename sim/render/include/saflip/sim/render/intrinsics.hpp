#pragma once
// The inspection camera's projection for rendering and for COLMAP (DESIGN 7, issue "does the
// inspection reconstruct?"): a pinhole with OpenCV's radial-tangential distortion (k1, k2, p1,
// p2, k3) or the equidistant fisheye model (k1..k4), in OpenCV's camera frame (x right, y down,
// z forward). A mission that gives only the field of view gets a distortion-free pinhole whose
// image spans exactly alpha x beta, the footprint the planner's equations assume (pixels are
// then not square unless the size matches the FOV's aspect).
//
// Host code: no allocation, O(1) per call (undistortion iterates a fixed number of times), any
// thread.

#include <Eigen/Core>
#include <array>
#include <string>

namespace saflip::sim {

enum class DistortionModel : std::uint8_t { kNone, kRadTan, kEquidistant };

struct Intrinsics {
  int width = 1280;
  int height = 960;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  DistortionModel model = DistortionModel::kNone;
  // kRadTan: k1, k2, p1, p2, k3 (OpenCV order); kEquidistant: k1, k2, k3, k4, unused.
  std::array<double, 5> d{};

  /// A distortion-free pinhole of `width` x `height` whose image spans hfov x vfov, centred.
  static Intrinsics from_fov(double hfov_rad, double vfov_rad, int width, int height);

  /// Image point (pixels, origin at the top-left pixel's corner) of a point in the camera frame
  /// (z > 0). Applies the distortion.
  [[nodiscard]] Eigen::Vector2d project(const Eigen::Vector3d& p_cam) const;
  /// Unit ray in the camera frame through image point `uv_px` (the inverse of project, by
  /// fixed-point iteration on the distortion).
  [[nodiscard]] Eigen::Vector3d ray(const Eigen::Vector2d& uv_px) const;
  /// Checks sizes, focal lengths and finiteness; the reason in `error` when it fails.
  [[nodiscard]] bool valid(std::string& error) const;
  /// COLMAP's camera line for cameras.txt: "MODEL W H params...".
  [[nodiscard]] std::string colmap_camera() const;
};

}  // namespace saflip::sim
