#pragma once
// The height of a bench-crest transition sweep (Mission, the crest transition). During the
// transition the crest and the berm behind it are cut from the surface of interest, so the planner
// holds its distance to the upper face only; the berm is still in the bottom of every image, and
// the image is at d_view only if the berm's nearest point in view is no nearer than d_view. The
// berm's height from the floor points seen before the transition is the rounded crest edge's, up
// to a metre low, and the image bottom then met the berm 18 m away. This measures the constraint
// itself on the scan: which points a level camera's image holds, and how far they are, depend on
// its height only through each point's drop below it, so one pass gives the lowest height. The
// mission passes the view pose's own height as the cut: the faces it holds at d_view or farther
// never bind, so what binds is the berm.

#include <Eigen/Core>
#include <span>

#include "saflip/core/planner_params.hpp"
#include "saflip/core/pose.hpp"

namespace saflip::core {

/// The lowest camera height (map z) from which every scan point lower than `cut_z_m` inside the
/// camera's horizontal field of view is either below the image (a level camera's frustum: more
/// than forward * tan(beta/2) below it) or at least d_view from the camera. The camera stands at
/// `camera_xy_map_m` and looks level along `heading_rad` (vehicle yaw + psi_cam). -inf when no point
/// constrains it (none below the cut in view, or all farther than d_view in plan); NaN when an
/// argument is not finite. Non-finite points are skipped. No allocation; O(points), one pass.
/// Pure; any thread.
[[nodiscard]] double cut_clear_height_m(std::span<const Eigen::Vector3f> points_sensor, const Transform& T_map_sensor,
                                        const Eigen::Vector2d& camera_xy_map_m, double heading_rad,
                                        const ViewParams& view, double cut_z_m);

/// One scan, for the mission to ask at the view pose it is about to publish (the berm moves
/// along the sweep metre by metre: asked at the vehicle's own position, the answer was a step
/// late and made the images worse than none). A view: the scan must outlive every call (the
/// planner's cycle).
struct ScanPoints {
  std::span<const Eigen::Vector3f> points_sensor;
  Transform T_map_sensor = Transform::Identity();

  /// cut_clear_height_m on this scan. No allocation; O(points).
  [[nodiscard]] double clear_height_m(const Eigen::Vector2d& camera_xy_map_m, double heading_rad,
                                      const ViewParams& view, double cut_z_m) const {
    return cut_clear_height_m(points_sensor, T_map_sensor, camera_xy_map_m, heading_rad, view, cut_z_m);
  }
};

}  // namespace saflip::core
