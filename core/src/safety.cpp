#include "saflip/core/safety.hpp"

#include <cmath>

namespace saflip::core {

const char* to_string(VetoReason r) {
  switch (r) {
    case VetoReason::kNone:
      return "none";
    case VetoReason::kEmptyHorizon:
      return "empty horizon";
    case VetoReason::kNonFinite:
      return "non-finite reference";
    case VetoReason::kStepTooLong:
      return "step longer than step_max";
    case VetoReason::kOutsideGeofence:
      return "reference outside the geofence";
    case VetoReason::kClearance:
      return "scan point closer than clearance_min";
  }
  return "unknown";
}

const char* to_string(StaleSensor s) {
  switch (s) {
    case StaleSensor::kNone:
      return "none";
    case StaleSensor::kLidar:
      return "lidar";
    case StaleSensor::kImu:
      return "imu";
    case StaleSensor::kPose:
      return "pose";
  }
  return "unknown";
}

SafetyVerdict check_horizon(std::span<const ViewPose> refs, const ViewPose& vehicle,
                            const NearestSource& all_scan_points, const SafetyParams& params) {
  SafetyVerdict v;
  if (refs.empty()) {
    v.reason = VetoReason::kEmptyHorizon;
    return v;
  }
  Eigen::Vector3d from = vehicle.p_map_m;
  const auto clearance = static_cast<float>(params.clearance_min_m);
  for (std::uint32_t k = 0; k < refs.size(); ++k) {
    const ViewPose& r = refs[k];
    v.step = k;
    if (!r.p_map_m.allFinite() || !std::isfinite(r.yaw_rad)) {
      v.reason = VetoReason::kNonFinite;
      return v;
    }
    const double step = (r.p_map_m - from).norm();
    if (step > params.step_max_m) {
      v.reason = VetoReason::kStepTooLong;
      v.value = step;
      return v;
    }
    if (!params.geofence.contains(r.p_map_m)) {
      v.reason = VetoReason::kOutsideGeofence;
      return v;
    }
    if (all_scan_points.any_within(r.p_map_m.cast<float>(), clearance)) {
      v.reason = VetoReason::kClearance;
      v.value = params.clearance_min_m;
      return v;
    }
    from = r.p_map_m;
  }
  v.step = 0;
  return v;
}

StaleSensor check_staleness(std::int64_t now_ns, const SensorTimes& times, const SafetyParams& params) {
  // Differences in int64: a caller passing INT64_MIN for "never" must not overflow.
  auto older_than = [now_ns](std::int64_t t_ns, std::int64_t limit_ns) {
    if (t_ns >= now_ns) {
      return false;
    }
    const auto age = static_cast<std::uint64_t>(now_ns) - static_cast<std::uint64_t>(t_ns);
    return age > static_cast<std::uint64_t>(limit_ns);
  };
  if (older_than(times.pose_t_ns, params.pose_max_age_ns)) {
    return StaleSensor::kPose;
  }
  if (older_than(times.lidar_t_ns, params.lidar_max_age_ns)) {
    return StaleSensor::kLidar;
  }
  if (older_than(times.imu_t_ns, params.imu_max_age_ns)) {
    return StaleSensor::kImu;
  }
  return StaleSensor::kNone;
}

}  // namespace saflip::core
