#pragma once
// Scan processing (DESIGN 4.3, 4.6): the organised scan arrives in the sensor frame; one pass
// transforms every point to `map` with T_map_sensor and applies the surface-of-interest filter.
// Two organised buffers come out, same layout as the input (rings x columns, column-major):
//   - all_map():     every point in map (invalid input stays NaN) - safety's clearance set;
//   - surface_map(): the points kept by the filter, the rest NaN  - the planner's surface set.
// Keeping rejected points as NaN (rather than compacting) keeps the scan organised, which the
// organised index exploits.
//
// The filter keeps a point p when, with r = p - x (x the vehicle position) and the camera
// heading h = yaw + psi_cam (horizontal; roll and pitch are not part of the view reference):
//   - it lies inside the horizontal cone: angle between h and r's horizontal part <= alpha/2 + margin
//     (so in front: r.h > 0);
//   - inside the vertical cone: elevation atan2(r.z, |r_xy|) within +-(beta/2 + margin);
//   - range_min <= |r| <= range_max;
//   - not below the ground band: r.z >= -ground_band_m (when ground_band_m > 0).
// FilterMode::kNone keeps every finite point (the paper's raw behaviour).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <span>

#include "saflip/core/planner_params.hpp"
#include "saflip/core/pose.hpp"

namespace saflip::core {

/// The filter's thresholds, precomputed once per parameter set (no trig in the per-point loop).
struct SurfaceFilter {
  bool keep_all = false;
  float cos_h = 0.0F;       // cos(alpha/2 + margin)
  float tan2_v = 0.0F;      // tan^2(beta/2 + margin)
  float range_min2 = 0.0F;
  float range_max2 = 0.0F;
  float ground_band_m = 0.0F;  // <= 0: off

  static SurfaceFilter from(const FilterParams& f, const ViewParams& v);
  /// r = p - x, h = unit horizontal camera heading. O(1), pure.
  [[nodiscard]] bool keep(const Eigen::Vector3f& r, const Eigen::Vector2f& h) const;
};

class ScanProcessor {
 public:
  /// Sizes both buffers for `max_points`. Allocates: start-up only. False when max_points is 0.
  bool init(std::uint32_t max_points);

  /// Transforms and filters one scan. `points_sensor` must have rings * columns points and fit
  /// the capacity; false (buffers emptied) otherwise. `vehicle` gives x and the heading of the
  /// cone. No allocation; O(points), one pass. Not thread-safe.
  bool process(std::span<const Eigen::Vector3f> points_sensor, std::uint32_t rings, std::uint32_t columns,
               const Transform& T_map_sensor, const ViewPose& vehicle, const ViewParams& view,
               const FilterParams& filter);

  [[nodiscard]] std::span<const Eigen::Vector3f> all_map() const { return {all_.get(), size_}; }
  [[nodiscard]] std::span<const Eigen::Vector3f> surface_map() const { return {surface_.get(), size_}; }
  [[nodiscard]] std::uint32_t rings() const { return rings_; }
  [[nodiscard]] std::uint32_t columns() const { return columns_; }
  /// Finite input points of the last scan, and how many of them the filter kept.
  [[nodiscard]] std::uint32_t finite_points() const { return finite_; }
  [[nodiscard]] std::uint32_t kept_points() const { return kept_; }
  /// Scans refused (layout did not fit) since init.
  [[nodiscard]] std::uint32_t refused_scans() const { return refused_; }

 private:
  std::unique_ptr<Eigen::Vector3f[]> all_;
  std::unique_ptr<Eigen::Vector3f[]> surface_;
  std::uint32_t capacity_ = 0;
  std::uint32_t size_ = 0, rings_ = 0, columns_ = 0;
  std::uint32_t finite_ = 0, kept_ = 0, refused_ = 0;
};

}  // namespace saflip::core
