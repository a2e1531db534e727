#pragma once
// Safety checks (DESIGN 4.5). Safety never changes a reference: it accepts a horizon or refuses
// it with a reason, and the mission holds. Checked for every reference of a candidate horizon:
//   - clearance: no scan point (every point of the scan, not only the surface of interest)
//     within clearance_min;
//   - step length: each step (from the vehicle to the first reference, then reference to
//     reference) no longer than step_max;
//   - geofence: inside the polygon and the z band;
//   - finite: a non-finite reference is refused outright.
// Sensor staleness is a separate check the mission runs first.
//
// All functions: no allocation; O(references x clearance query) / O(1); pure; any thread.

#include <cstdint>
#include <span>

#include "saflip/core/nearest_source.hpp"
#include "saflip/core/planner_params.hpp"
#include "saflip/core/pose.hpp"

namespace saflip::core {

enum class VetoReason : std::uint8_t {
  kNone,
  kEmptyHorizon,     // nothing to check: a planner without references may not fly
  kNonFinite,        // a reference has a NaN or infinite coordinate
  kStepTooLong,      // a step exceeds step_max
  kOutsideGeofence,  // a reference leaves the polygon or the z band
  kClearance,        // a scan point lies within clearance_min of a reference
};
[[nodiscard]] const char* to_string(VetoReason r);

struct SafetyVerdict {
  VetoReason reason = VetoReason::kNone;
  std::uint32_t step = 0;  // index of the offending reference
  double value = 0.0;      // the step length (kStepTooLong); the radius checked (kClearance)
  [[nodiscard]] bool accepted() const { return reason == VetoReason::kNone; }
};

/// Checks references in order and returns the first violation found (checks per reference:
/// finite, step, geofence, clearance - cheapest first).
SafetyVerdict check_horizon(std::span<const ViewPose> refs, const ViewPose& vehicle,
                            const NearestSource& all_scan_points, const SafetyParams& params);

enum class StaleSensor : std::uint8_t { kNone, kLidar, kImu, kPose };
[[nodiscard]] const char* to_string(StaleSensor s);

/// Time of the newest sample of each sensor (CLOCK_MONOTONIC ns). A sensor that has never
/// delivered is stale from the start (use a time far in the past).
struct SensorTimes {
  std::int64_t lidar_t_ns = 0;
  std::int64_t imu_t_ns = 0;
  std::int64_t pose_t_ns = 0;
};

/// First stale sensor (pose, then LiDAR, then IMU: the pose matters most), or kNone. A sample
/// from the future (clock skew) counts as fresh: it is the driver's job to map clocks.
StaleSensor check_staleness(std::int64_t now_ns, const SensorTimes& times, const SafetyParams& params);

}  // namespace saflip::core
