#pragma once
// One planner cycle on a completed scan (DESIGN 4, 6): scan processing (transform to map and the
// surface-of-interest filter), one index over the surface of interest for the whole horizon, one
// index over every scan point for safety's clearance, then the mission update (horizon + safety).
//
// Why two indexes: the horizon must see only the face (4.3) but clearance is against every point
// (4.5). Rebuilding the organised index is one streaming read, far cheaper than a brute-force
// clearance test of N references against the whole scan (N passes). The clearance index is built
// on the caller's sensor-frame scan as it is (no transformed copy) and asked through
// SensorFrameSource; the scan must therefore stay unchanged until cycle() returns.
//
// Threading: one thread. init() allocates; cycle() does not (guard-tested).

#include <cstdint>
#include <span>

#include "saflip/core/mission.hpp"
#include "saflip/core/pose.hpp"
#include "saflip/core/spatial_index.hpp"
#include "saflip/core/surface_filter.hpp"

namespace saflip::core {

/// A completed organised scan in the sensor frame.
struct ScanView {
  std::span<const Eigen::Vector3f> points_sensor;  // rings x columns, column-major, NaN = no return
  std::uint32_t rings = 0;
  std::uint32_t columns = 0;
  Transform T_map_sensor = Transform::Identity();  // at the scan's time
};

class Planner {
 public:
  /// Sizes everything for scans of at most max_points points and max_rings rings. Allocates.
  /// False on a bad route or parameters (core::check), or zero sizes.
  bool init(const PlannerParams& params, const MissionRoute& route, std::uint32_t max_points, std::uint32_t max_rings);

  /// Filter + both index rebuilds + mission update; `scan.points_sensor` is read during the call only. A scan that does
  /// not fit is counted and the mission runs on empty sets (no surface -> HOLD). No allocation; O(points + N queries).
  const MissionOutput& cycle(const ScanView& scan, const MissionInput& in);

  [[nodiscard]] Mission& mission() { return mission_; }
  [[nodiscard]] const Mission& mission() const { return mission_; }
  [[nodiscard]] const ScanProcessor& scan() const { return scan_; }
  [[nodiscard]] const OrganisedIndex& surface_index() const { return surface_index_; }
  [[nodiscard]] const OrganisedIndex& all_index() const { return all_index_; }
  [[nodiscard]] const PlannerParams& params() const { return params_; }
  /// Scans that could not be processed or indexed, since init.
  [[nodiscard]] std::uint32_t refused_scans() const { return refused_scans_; }

 private:
  PlannerParams params_{};
  ScanProcessor scan_{};
  OrganisedIndex surface_index_{};
  OrganisedIndex all_index_{};
  Mission mission_{};
  std::uint32_t refused_scans_ = 0;
};

}  // namespace saflip::core
