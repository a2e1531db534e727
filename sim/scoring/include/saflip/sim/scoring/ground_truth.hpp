#pragma once
// Ground-truth measurements against the world (DESIGN 7.1). They use the TRUE surface and the
// TRUE vehicle pose, never the scan or the pose estimate the planner saw.
//
// Host code: functions that return vectors allocate; the rest do not. All are const on the world
// and may run on several threads at once.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "saflip/core/pose.hpp"
#include "saflip/sim/scoring/camera.hpp"
#include "saflip/sim/world/world.hpp"

namespace saflip::sim {

/// d_true: distance from the camera to the nearest true surface point inside its view frustum.
/// Exact when the unconstrained nearest point lies in the frustum; otherwise the minimum over
/// rays (the nearest point in a frustum is the first hit along some ray): an edge-inclusive
/// grid x grid over the image, refined twice around the best ray. nullopt when no surface is in
/// view within max_range_m. One nearest query, or 3 grid^2 casts; no allocation.
std::optional<double> true_viewing_distance(const World& world, const CameraModel& cam, const core::ViewPose& body,
                                            double max_range_m, int grid = 17);

/// True when surface point p (with outward unit normal n) is visible from the camera: inside its
/// frustum, facing it, and not occluded. No allocation; one occlusion ray.
bool visible_from(const World& world, const CameraFrame& camera, const Eigen::Vector3d& p_map_m,
                  const Eigen::Vector3d& normal);

/// Overlap of image a with image b: the fraction of a's surface hits (a cell-centred grid of
/// grid_u x grid_v rays over a's image, within max_range_m) visible in image b. nullopt when a
/// sees no surface. O(grid_u grid_v) casts; no allocation.
std::optional<double> image_overlap(const World& world, const CameraModel& cam, const core::ViewPose& a,
                                    const core::ViewPose& b, double max_range_m, int grid_u = 48, int grid_v = 32);

/// Region of interest of a mission (DESIGN 8): a polygon in x-y, a z band and, optionally, the
/// surface kinds that count (empty = all, e.g. {kFace} to leave berms and floors out).
struct RegionOfInterest {
  std::vector<Eigen::Vector2d> polygon_xy_m;
  double z_min_m = -1e9;
  double z_max_m = 1e9;
  std::vector<SurfaceKind> kinds;

  [[nodiscard]] bool contains(const Eigen::Vector3d& p_map_m) const;
};

struct SurfaceSample {
  Eigen::Vector3d p_map_m;
  Eigen::Vector3d normal;
};

/// Area-uniform random samples of the ROI's surface, about one per spacing_m^2, seeded.
/// Allocates; O(triangles + samples).
std::vector<SurfaceSample> sample_roi_surface(const TriangleMesh& mesh, const RegionOfInterest& roi, double spacing_m,
                                              std::uint64_t seed);

/// Coverage: fraction of samples visible from at least one capture pose no farther than
/// max_distance_m (1.5 d_view in DESIGN 7.1). NaN when there are no samples. O(samples x
/// poses) frustum tests plus one occlusion ray per candidate; no allocation.
double coverage(const World& world, const CameraModel& cam, std::span<const core::ViewPose> poses,
                std::span<const SurfaceSample> samples, double max_distance_m);

/// Minimum distance from the path (a polyline, checked every step_m along each segment) to the
/// true surface; +inf when nothing is within search_radius_m. `at_m`, when given, gets the path
/// point where the minimum is (unchanged when nothing is in range). No allocation.
double min_clearance(const World& world, std::span<const Eigen::Vector3d> path_m, double step_m = 0.25,
                     double search_radius_m = 1000.0, Eigen::Vector3d* at_m = nullptr);

/// Length of the polyline in metres. No allocation, O(n).
double path_length(std::span<const Eigen::Vector3d> path_m);

}  // namespace saflip::sim
