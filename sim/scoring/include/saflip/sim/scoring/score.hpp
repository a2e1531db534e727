#pragma once
// Scores one flown mission from ground truth (DESIGN 7.1): per-capture viewing distance error
// and overlaps, then their statistics, coverage of the region of interest, clearance, path
// length and return home. Host code: allocates; O(captures x image grid) casts; one thread.

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "saflip/sim/scoring/camera.hpp"
#include "saflip/sim/scoring/captures.hpp"
#include "saflip/sim/scoring/ground_truth.hpp"
#include "saflip/sim/scoring/stats.hpp"

namespace saflip::sim {

struct ScoringParams {
  CameraModel camera;
  double d_view_m = 20.0;
  double max_range_m = 120.0;     // camera rays beyond this see nothing
  double coverage_factor = 1.5;   // a sample counts when seen from within factor x d_view
  double home_tolerance_m = 1.0;  // "returned home": final true position this close to the start
  int distance_grid = 17;         // per refinement level (true_viewing_distance)
  int overlap_grid_u = 48;
  int overlap_grid_v = 32;
};

struct CaptureScore {
  std::optional<double> d_true_m;         // nullopt: no surface in view
  std::optional<double> forward_overlap;  // with the next capture of the same sweep
  std::optional<double> side_overlap;     // best match in the adjacent (next) sweep
};

struct FlightScore {
  std::vector<CaptureScore> per_capture;  // same order as the captures given
  Stats viewing_distance_error_m;         // |d_true - d_view| over captures with a surface in view
  Stats forward_overlap;
  Stats side_overlap;
  double coverage = 0.0;  // NaN when the ROI has no samples
  double min_clearance_m = 0.0;
  Eigen::Vector3d min_clearance_at_m = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double path_length_m = 0.0;
  bool returned_home = false;
};

/// `captures` in capture order; `true_path_m` the true positions from take-off to the end;
/// `roi_samples` from sample_roi_surface (empty: coverage NaN).
FlightScore score_flight(const World& world, const ScoringParams& params, std::span<const Capture> captures,
                         std::span<const Eigen::Vector3d> true_path_m, std::span<const SurfaceSample> roi_samples);

}  // namespace saflip::sim
