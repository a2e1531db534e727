#pragma once
// Scan processing (DESIGN 4.3, 4.6): the organised scan arrives in the sensor frame; one pass
// transforms every point to `map` with T_map_sensor and applies the surface-of-interest filter into
// one organised buffer (rings x columns, column-major, like the input):
//   - surface_map(): the points kept by the filter, in map, the rest NaN - the planner's surface
//     set - holding only the input columns that keep at least one point, in input order
//     (surface_columns() of them). Within a column rejected points stay as NaN, so the buffer is
//     still an organised scan, which the organised index exploits; dropping whole columns (the
//     view cone keeps about a fifth of a spinning LiDAR's azimuths) cuts the memory written and
//     the index built over it by the same factor. Safety's clearance set (every point) needs no copy: distances do not
// change under a rigid transform, so the planner indexes the sensor-frame scan itself and moves the
// query into the sensor frame (SensorFrameSource below) - one buffer write per point saved.
//
// The filter keeps a point p when, with r = p - x (x the vehicle position) and the camera
// heading h = yaw + psi_cam (horizontal; roll and pitch are not part of the view reference):
//   - it lies inside the horizontal cone: angle between h and r's horizontal part <= alpha/2 + margin
//     (so in front: r.h > 0) - or, on the side the vehicle sweeps toward (`travel_side`), up to
//     FilterParams::ahead_rad from h when it is no more than floor_min_below_m below the vehicle:
//     a face ahead across an internal corner, not the crest and berm of the bench below (those
//     beside the camera's view moved the face-span yaw and lowered the side overlap on a 55 deg
//     pit by 0.008 on average);
//   - inside the vertical cone: elevation atan2(r.z, |r_xy|) within +-(beta/2 + margin);
//   - range_min <= |r| <= range_max;
//   - not below the ground band: r.z >= -ground_band_m (when ground_band_m > 0);
//   - not on a floor: a point more than floor_min_below_m below the vehicle whose column (the
//     rings a stride below and above it) slopes less than floor_slope_max - ground, bench floors
//     and berms, told from faces of any angle by the organised scan's local slope.
//   Of the floor points inside the camera's own cone, the highest one nearer than d_view - kNearFloorMargin_m is kept
//   (near_floor_top_z_m), and the highest one nearer than d_view + kNearFloorMargin_m
//   (view_floor_top_z_m).
// FilterMode::kNone keeps every finite point (the paper's raw behaviour).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <span>

#include "saflip/core/nearest_source.hpp"
#include "saflip/core/planner_params.hpp"
#include "saflip/core/pose.hpp"

namespace saflip::core {

/// A floor point counts as near (ScanProcessor::near_floor_top_z_m) when it is this much nearer
/// than d_view: the capture tolerance (0.5 m) plus as much again for the vehicle's distance error.
inline constexpr double kNearFloorMargin_m = 1.0;

/// The filter's thresholds, precomputed once per parameter set (no trig in the per-point loop).
struct SurfaceFilter {
  bool keep_all = false;
  float cos2_h = 0.0F;  // cos^2(alpha/2 + margin)
  float tan2_v = 0.0F;  // tan^2(beta/2 + margin)
  float range_min2 = 0.0F;
  float range_max2 = 0.0F;
  float ground_floor_m = 0.0F;  // lowest r.z kept: -ground_band_m, or -inf when the band is off

  static SurfaceFilter from(const FilterParams& f, const ViewParams& v);
  /// r = p - x, h = unit horizontal camera heading. O(1), pure. Inline: it runs once per point
  /// of every scan, and an out-of-line call there costs more than the test itself.
  [[nodiscard]] bool keep(const Eigen::Vector3f& r, const Eigen::Vector2f& h) const;
};

inline bool SurfaceFilter::keep(const Eigen::Vector3f& r, const Eigen::Vector2f& h) const {
  // Bitwise & and | only: no branch, so the per-point loop vectorises. A NaN fails every test.
  const float rxy2 = r.x() * r.x() + r.y() * r.y();
  const float r2 = rxy2 + r.z() * r.z();
  const float along = r.x() * h.x() + r.y() * h.y();
  // Horizontal cone: along / |r_xy| >= cos_h with along > 0 (squared form avoids the sqrt).
  const bool in_h = (along > 0.0F) & (along * along >= cos2_h * rxy2);
  // Vertical cone: |r.z| <= tan_v |r_xy|.
  const bool in_v = r.z() * r.z() <= tan2_v * rxy2;
  const bool in_range = (r2 >= range_min2) & (r2 <= range_max2);
  const bool above_band = r.z() >= ground_floor_m;
  return keep_all | (in_h & in_v & in_range & above_band);
}

class ScanProcessor {
 public:
  /// Sizes both buffers for `max_points`. Allocates: start-up only. False when max_points is 0.
  bool init(std::uint32_t max_points);

  /// Transforms and filters one scan. `points_sensor` must have rings * columns points and fit
  /// the capacity; false (buffers emptied) otherwise. `vehicle` gives x and the heading of the
  /// cone; `travel_side` (+1 the camera's left, -1 its right, 0 none) the side the cone reaches
  /// ahead on (FilterParams::ahead_rad). A non-finite T_map_sensor or vehicle pose refuses the scan
  /// (counted) and empties the buffers. No allocation; O(points), one pass. Not thread-safe.
  bool process(std::span<const Eigen::Vector3f> points_sensor, std::uint32_t rings, std::uint32_t columns,
               const Transform& T_map_sensor, const ViewPose& vehicle, const ViewParams& view,
               const FilterParams& filter, int travel_side = 0);

  /// rings() x surface_columns() points.
  [[nodiscard]] std::span<const Eigen::Vector3f> surface_map() const { return {surface_.get(), size_}; }
  [[nodiscard]] std::uint32_t rings() const { return rings_; }
  /// Columns of the input scan, and of those the columns that kept a point.
  [[nodiscard]] std::uint32_t columns() const { return columns_; }
  [[nodiscard]] std::uint32_t surface_columns() const { return surface_columns_; }
  /// Finite input points of the last scan, and how many of them the filter kept.
  [[nodiscard]] std::uint32_t finite_points() const { return finite_; }
  [[nodiscard]] std::uint32_t kept_points() const { return kept_; }
  /// Scans refused (layout did not fit, or a non-finite transform or vehicle pose) since init.
  [[nodiscard]] std::uint32_t refused_scans() const { return refused_; }
  /// Points of the last scan the cone kept and floor rejection dropped.
  [[nodiscard]] std::uint32_t floor_points() const { return floor_; }
  /// The highest floor point of the last scan (map z) that lies inside the view cone nearer than
  /// d_view - kNearFloorMargin_m, or NaN when there is none: a floor that close is in the image,
  /// nearer than the face (the mission keeps its view poses high enough above it, see
  /// Mission::set_view_floor).
  [[nodiscard]] float near_floor_top_z_m() const { return near_floor_top_z_m_; }
  /// The same for floor points nearer than d_view + kNearFloorMargin_m: from a view pose held above
  /// a floor, the floor is still in the scan's wider cone about d_view away, so the mission keeps
  /// its bound while this sees the floor; and a berm right behind a bench crest lies there too
  /// (Mission::set_view_floor, the crest transition).
  [[nodiscard]] float view_floor_top_z_m() const { return view_floor_top_z_m_; }
  /// Points the filter kept whose map coordinates were not finite (dropped), since init.
  [[nodiscard]] std::uint32_t non_finite_points() const { return non_finite_; }

 private:
  std::unique_ptr<Eigen::Vector3f[]> surface_;
  std::uint32_t capacity_ = 0;
  std::uint32_t size_ = 0, rings_ = 0, columns_ = 0, surface_columns_ = 0;
  std::uint32_t finite_ = 0, kept_ = 0, refused_ = 0, non_finite_ = 0, floor_ = 0;
  float near_floor_top_z_m_ = 0.0F;
  float view_floor_top_z_m_ = 0.0F;
};

/// A point set indexed in the sensor frame, asked in map: queries are moved with T_sensor_map and
/// answers back with T_map_sensor. Exact up to float rounding of the transform (~1e-6 relative).
/// No allocation; the cost of the inner source plus two 3x3 transforms. Defined inline, like
/// OrganisedSource, so that code built with RTTI (tests, host tools) finds its type information
/// although core is built without.
class SensorFrameSource final : public NearestSource {
 public:
  SensorFrameSource(const NearestSource& inner_sensor_frame, const Transform& T_map_sensor)
      : inner_(&inner_sensor_frame),
        R_map_sensor_(T_map_sensor.linear().cast<float>()),
        t_map_sensor_(T_map_sensor.translation().cast<float>()) {}
  bool nearest(const Eigen::Vector3f& q_map, Eigen::Vector3f& p_map) const override {
    Eigen::Vector3f p_sensor;
    if (!inner_->nearest(R_map_sensor_.transpose() * (q_map - t_map_sensor_), p_sensor)) {
      return false;
    }
    p_map = R_map_sensor_ * p_sensor + t_map_sensor_;
    return true;
  }
  [[nodiscard]] bool any_within(const Eigen::Vector3f& q_map, float radius_m) const override {
    return inner_->any_within(R_map_sensor_.transpose() * (q_map - t_map_sensor_), radius_m);
  }

 private:
  const NearestSource* inner_;
  Eigen::Matrix3f R_map_sensor_;
  Eigen::Vector3f t_map_sensor_;
};

}  // namespace saflip::core
