#pragma once
// The inspection camera as scoring sees it (DESIGN 7.1): a pinhole with horizontal FOV alpha and
// vertical FOV beta, looking along body +x turned by its yaw in the body frame, roll and pitch
// zero (the planner commands zero roll and pitch, DESIGN 4.1).
//
// Image coordinates: u in [-1, 1] left to right, v in [-1, 1] bottom to top; (0, 0) is the
// optical axis. All functions: no allocation (except footprint), O(1), any thread.

#include <Eigen/Core>
#include <numbers>
#include <vector>

#include "saflip/core/pose.hpp"
#include "saflip/sim/world/world.hpp"

namespace saflip::sim {

struct CameraModel {
  double hfov_rad = 69.4 * std::numbers::pi / 180.0;  // alpha (paper default)
  double vfov_rad = 45.0 * std::numbers::pi / 180.0;  // beta
  double yaw_in_body_rad = 0.0;                       // psi_cam from calibration
};

/// The camera's axes in map for a vehicle at `body`: forward (optical axis), left, up.
struct CameraFrame {
  Eigen::Vector3d origin_m;
  Eigen::Vector3d forward, left, up;
  double tan_half_h, tan_half_v;

  CameraFrame(const CameraModel& cam, const core::ViewPose& body);
  /// Direction (not unit) of image point (u, v).
  [[nodiscard]] Eigen::Vector3d ray(double u, double v) const;
  /// True when p is in front of the camera and inside the image rectangle (edges included).
  [[nodiscard]] bool in_frustum(const Eigen::Vector3d& p_map_m) const;
};

/// Cell-centred image grid coordinate i of n: -1 + (2 i + 1) / n.
inline double grid_centre(int i, int n) {
  return -1.0 + (2.0 * i + 1.0) / n;
}
/// Edge-inclusive image grid coordinate i of n (n >= 2): -1 + 2 i / (n - 1).
inline double grid_edge(int i, int n) {
  return -1.0 + 2.0 * i / (n - 1);
}

/// Where the image border meets the surface: `per_edge` rays along each of the four edges,
/// counter-clockwise from the bottom-left corner; rays that miss (or hit beyond max_range_m) are
/// left out. Allocates the result. O(per_edge) casts.
std::vector<Eigen::Vector3d> image_footprint(const World& world, const CameraModel& cam, const core::ViewPose& body,
                                             int per_edge, double max_range_m);

}  // namespace saflip::sim
