#include "saflip/core/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "saflip/core/cut_clearance.hpp"

namespace saflip::core {

bool Planner::init(const PlannerParams& params, const MissionRoute& route, std::uint32_t max_points,
                   std::uint32_t max_rings) {
  params_ = params;
  refused_scans_ = 0;
  return mission_.init(route, params) && scan_.init(max_points) && surface_index_.init(max_points, max_rings) &&
         all_index_.init(max_points, max_rings);
}

const MissionOutput& Planner::cycle(const ScanView& scan, const MissionInput& in) {
  // A bench-crest transition cuts the first crest from the surface of interest (Mission).
  FilterParams filter = params_.filter;
  const double cut_z_m = mission_.surface_cut_z_m();
  const bool cut = std::isfinite(cut_z_m) && filter.mode == FilterMode::kCone && in.vehicle.p_map_m.allFinite();
  if (cut) {
    filter.ground_band_m = std::max(0.1, in.vehicle.p_map_m.z() - cut_z_m);
  }
  bool ok = scan_.process(scan.points_sensor, scan.rings, scan.columns, scan.T_map_sensor, in.vehicle, params_.view,
                          filter, mission_.travel_side());
  mission_.set_surface_cut_applied(cut ? cut_z_m : std::numeric_limits<double>::quiet_NaN());
  // A refused scan leaves both sets empty, and an index refusing a layout is empty too.
  ok = surface_index_.rebuild(scan_.surface_map(), scan_.rings(), scan_.surface_columns()) && ok;
  // Every point, in the sensor frame (a refused scan leaves this index empty too).
  ok = (ok ? all_index_.rebuild(scan.points_sensor, scan.rings, scan.columns) : all_index_.rebuild({}, 0, 0)) && ok;
  if (!ok) {
    ++refused_scans_;
  }
  const OrganisedSource surface(surface_index_, scan_.surface_map());
  const OrganisedSource all_sensor(all_index_, scan.points_sensor);
  const SensorFrameSource all(all_sensor, scan.T_map_sensor);
  mission_.set_view_floor(scan_.near_floor_top_z_m(), scan_.view_floor_top_z_m());
  const ScanPoints points{scan.points_sensor, scan.T_map_sensor};
  mission_.set_scan_points(ok ? &points : nullptr);
  const MissionOutput& out = mission_.update(in, surface, all);
  mission_.set_scan_points(nullptr);  // it points into this call's scan
  return out;
}

}  // namespace saflip::core
