#pragma once
// How good a reconstruction is, against the simulator's ground truth (the paper's figure is a
// cloud-to-cloud mean of 0.256 m): each reconstructed point's distance to the true mesh
// (cloud-to-mesh, exact closest point on the triangles, as CloudCompare's C2M_DIST measures), the
// fraction of the region of interest with a reconstructed point within a radius, and, for a
// reconstruction without pose priors, how far its cameras are from the true capture positions
// after the best similarity transform (Umeyama).
//
// Host code: allocates; one thread.

#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "saflip/sim/scoring/ground_truth.hpp"
#include "saflip/sim/world/world.hpp"

namespace saflip::sim {

struct CloudScore {
  std::size_t points = 0;
  double c2m_mean_m = 0.0;
  double c2m_median_m = 0.0;
  double c2m_p95_m = 0.0;
  double roi_coverage = 0.0;        // fraction of ROI samples with a point within the radius
  std::vector<double> distances_m;  // per point, for colouring
};

/// Distances of `cloud` to the true surface and coverage of `roi` within `radius_m`. Points with
/// no surface within `max_distance_m` count at that distance.
CloudScore score_cloud(const World& truth, std::span<const Eigen::Vector3d> cloud, std::span<const SurfaceSample> roi,
                       double radius_m, double max_distance_m = 1000.0);

struct CameraAlignment {
  std::size_t cameras = 0;
  Eigen::Matrix4d T_truth_model = Eigen::Matrix4d::Identity();  // similarity: scale, rotation, translation
  double scale = 1.0;
  double position_error_mean_m = 0.0;
  double position_error_max_m = 0.0;
};

/// The similarity that maps `model` camera centres onto `truth` (same order, at least 3) and the
/// residual position errors. False when fewer than 3 pairs or they are degenerate.
bool align_cameras(std::span<const Eigen::Vector3d> model, std::span<const Eigen::Vector3d> truth,
                   CameraAlignment& out);

}  // namespace saflip::sim
