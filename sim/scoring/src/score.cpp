#include "saflip/sim/scoring/score.hpp"

#include <algorithm>
#include <cmath>

namespace saflip::sim {

FlightScore score_flight(const World& world, const ScoringParams& prm, std::span<const Capture> captures,
                         std::span<const Eigen::Vector3d> true_path_m, std::span<const SurfaceSample> roi_samples) {
  FlightScore out;
  out.per_capture.resize(captures.size());
  std::vector<double> vd_errors, forward, side;
  for (std::size_t i = 0; i < captures.size(); ++i) {
    auto& cs = out.per_capture[i];
    cs.d_true_m = true_viewing_distance(world, prm.camera, captures[i].pose, prm.max_range_m, prm.distance_grid);
    if (cs.d_true_m) {
      vd_errors.push_back(std::abs(*cs.d_true_m - prm.d_view_m));
    }
  }
  // Forward: consecutive captures of one sweep, in capture order. Captures outside any sweep
  // (sweep < 0: the transit, a vertical overlap switch) are images too but pair with nothing.
  for (std::size_t i = 0; i + 1 < captures.size(); ++i) {
    if (captures[i].sweep < 0) {
      continue;
    }
    std::size_t next = i + 1;
    while (next < captures.size() && captures[next].sweep != captures[i].sweep) {
      ++next;
    }
    if (next == captures.size()) {
      continue;
    }
    // Only the immediate successor within the sweep: a sweep interrupted by another one and
    // resumed later still pairs its neighbours.
    out.per_capture[i].forward_overlap = image_overlap(world, prm.camera, captures[i].pose, captures[next].pose,
                                                       prm.max_range_m, prm.overlap_grid_u, prm.overlap_grid_v);
    if (out.per_capture[i].forward_overlap) {
      forward.push_back(*out.per_capture[i].forward_overlap);
    }
  }
  // Side: each capture against its best match in the next sweep that has captures.
  std::vector<int> sweeps;
  for (const auto& c : captures) {
    if (c.sweep >= 0) {
      sweeps.push_back(c.sweep);
    }
  }
  std::sort(sweeps.begin(), sweeps.end());
  sweeps.erase(std::unique(sweeps.begin(), sweeps.end()), sweeps.end());
  for (std::size_t i = 0; i < captures.size(); ++i) {
    if (captures[i].sweep < 0) {
      continue;
    }
    const auto it = std::upper_bound(sweeps.begin(), sweeps.end(), captures[i].sweep);
    if (it == sweeps.end()) {
      continue;
    }
    std::optional<double> best;
    for (const auto& other : captures) {
      if (other.sweep != *it) {
        continue;
      }
      const auto o = image_overlap(world, prm.camera, captures[i].pose, other.pose, prm.max_range_m, prm.overlap_grid_u,
                                   prm.overlap_grid_v);
      if (o && (!best || *o > *best)) {
        best = o;
      }
    }
    out.per_capture[i].side_overlap = best;
    if (best) {
      side.push_back(*best);
    }
  }
  out.viewing_distance_error_m = compute_stats(vd_errors);
  out.forward_overlap = compute_stats(forward);
  out.side_overlap = compute_stats(side);
  std::vector<core::ViewPose> poses;
  poses.reserve(captures.size());
  for (const auto& c : captures) {
    poses.push_back(c.pose);
  }
  out.coverage = coverage(world, prm.camera, poses, roi_samples, prm.coverage_factor * prm.d_view_m);
  out.min_clearance_m = min_clearance(world, true_path_m, 0.25, 1000.0, &out.min_clearance_at_m);
  out.path_length_m = path_length(true_path_m);
  out.returned_home =
      true_path_m.size() >= 2 && (true_path_m.back() - true_path_m.front()).norm() <= prm.home_tolerance_m;
  return out;
}

}  // namespace saflip::sim
