#pragma once
// One cycle of the flight software (DESIGN 6), over HAL interfaces only and with no OS call:
//
//   take what the sensors delivered (IMU samples, the newest pose, a completed LiDAR scan)
//   -> when it is time to plan: deskew the newest scan (filter.deskew), then scan processing +
//      both indexes + horizon + mission + safety (core::Planner) on it
//   -> emit the reference -> update health -> push telemetry and mission events into lock-free
//      rings a non-real-time thread drains.
//
// When to plan. A view pose is a place the camera must actually be, so a new horizon is planned
// when the current reference has been reached (position within reach_position_m, yaw within
// reach_yaw_rad: inside the capture tolerance of DESIGN 7.1), when there is none, or when it has not
// been reached within replan_timeout_ns (wind, a limit). Replanning on every scan instead would
// move the first view pose ahead of a vehicle that never arrives. Between plans the mission still
// runs on the last scan's indexes whenever a sensor goes stale or it is holding, so HOLD, resume
// and the hold timeout never wait for a scan.
//
// Paused (the autopilot has not handed control over, or its link is lost): the cycle keeps taking
// sensor data but the mission does not run; the reference is a hold at the vehicle's current pose,
// renewed every cycle, so whenever the autopilot does switch to the companion's mode it holds where
// it is instead of flying to a stale target. resume() continues the mission where it stopped (same
// state, same landmark) with a fresh plan; the paused time does not count toward hold_timeout.
//
// Pose reset (PoseEstimate::reset_epoch changes): the estimator jumped, so the reference and any
// scan placed with the old estimate are dropped; the cycle holds at the new pose and replans on the
// next scan.
//
// Deskew (core/scan_deskew.hpp, `filter.deskew`, on by default, never with `imu: none`): every IMU
// sample's rate goes into the deskewer's history as it arrives; a scan is placed in map with the
// pose taken at its arrival, so that pose's time is the scan's reference time, and the scan is
// deskewed to it when the planner takes it (only planned scans are deskewed: a scan replaced by
// the next before a plan costs nothing). A scan that cannot be deskewed (no per-point times, the
// IMU silent over its window, no pose at its arrival) is planned on as it came, and counted.
//
// Threading: one thread (the real-time one). init() allocates; step() does not (guard-tested).

#include <array>
#include <cstdint>
#include <memory>
#include <span>

#include "saflip/core/planner.hpp"
#include "saflip/core/scan_deskew.hpp"
#include "saflip/hal/imu.hpp"
#include "saflip/hal/lidar.hpp"
#include "saflip/hal/pose.hpp"
#include "saflip/hal/reference.hpp"
#include "saflip/rt/spsc_ring.hpp"

namespace saflip::rt {

struct CycleConfig {
  core::Transform T_base_sensor = core::Transform::Identity();  // LiDAR extrinsic
  // Tighter than an image's tolerance (0.5 m, 5 deg): the pose estimate is not the truth, and a
  // reference declared reached at the edge of the tolerance would often be missed in truth.
  double reach_position_m = 0.25;
  double reach_yaw_rad = core::deg_to_rad(2.5);
  std::int64_t replan_timeout_ns = 20'000'000'000;
  bool auto_start = true;  // start the mission once a pose and a scan have arrived (and not paused)
  // False when the vehicle carries no IMU for saflip (configuration `imu: none`): the IMU is then
  // not a staleness input. Everything else (DESIGN 4.5) still holds.
  bool imu_required = true;
};

/// Health of the flight software as one cycle saw it.
struct Health {
  core::StaleSensor stale = core::StaleSensor::kNone;
  hal::ImuHealth imu = hal::ImuHealth::kNoData;
  std::uint64_t lidar_scans = 0;
  std::uint64_t lidar_partial_scans = 0;
  std::uint64_t lidar_dropped_packets = 0;  // all drop reasons
  std::uint64_t imu_samples = 0;
  std::uint64_t imu_dropped = 0;
  std::uint32_t planner_refused_scans = 0;
  std::uint64_t reference_send_failures = 0;
  std::uint64_t telemetry_dropped = 0;
  std::uint64_t pose_resets = 0;         // reset_epoch changes seen
  bool deskew_on = false;                // filter.deskew and an IMU
  core::DeskewCounters deskew{};         // scans deskewed / passed through, rates refused
  std::uint64_t scans_not_deskewed = 0;  // planned on as they came while deskew_on (sum of the reasons)
};

/// What one cycle hands to the non-real-time side. A fixed-size value: copying never allocates.
struct TelemetryFrame {
  std::int64_t t_ns = 0;
  std::uint64_t cycle = 0;
  core::MissionState state = core::MissionState::kIdle;
  std::uint32_t landmark = 0;
  bool have_pose = false;
  core::ViewPose vehicle{};
  bool has_reference = false;
  core::ViewPose reference{};
  bool reference_is_view_pose = false;  // a view pose of the step rule (an image), not a leg or a hold
  bool planned = false;                 // the planner ran on a new scan this cycle
  bool reached = false;                 // the previous reference was reached this cycle
  core::ViewPose reached_pose{};        // that reference (a capture candidate)
  bool paused = false;                  // the mission is paused (autopilot not in the companion's mode)
  bool pose_reset = false;              // the pose estimate's reset epoch changed this cycle
  std::uint64_t scan_sequence = 0;
  std::uint32_t horizon_count = 0;
  std::array<core::ViewPose, core::kMaxHorizon> horizon{};
  core::SafetyVerdict verdict{};
  core::StepStatus surface = core::StepStatus::kOk;
  Health health{};
};

inline constexpr std::size_t kTelemetryRing = 64;
inline constexpr std::size_t kEventRing = 256;
using TelemetryRing = SpscRing<TelemetryFrame, kTelemetryRing>;
using EventRing = SpscRing<core::MissionEvent, kEventRing>;

struct CycleIo {
  hal::LidarSource* lidar = nullptr;
  hal::ImuSource* imu = nullptr;
  hal::PoseSource* pose = nullptr;
  hal::ReferenceSink* reference = nullptr;
  TelemetryRing* telemetry = nullptr;  // optional
  EventRing* events = nullptr;         // optional
};

class FlightCycle {
 public:
  /// Sizes the planner and the scan buffer for the LiDAR source's rings x max_columns. Allocates:
  /// call at start-up. False when an interface is missing or the planner refuses the parameters.
  bool init(const CycleConfig& cfg, const core::PlannerParams& params, const core::MissionRoute& route,
            const CycleIo& io);

  /// One cycle at time now_ns. No allocation, no OS call; O(scan points + N queries) when it
  /// plans, O(1) otherwise.
  void step(std::int64_t now_ns);

  /// Operator commands, from the same thread.
  bool start(std::int64_t now_ns);
  void abort(std::int64_t now_ns);
  /// The flight software's failsafe: the mission flies home (core::Mission::command_return) with
  /// a fresh plan; false when it cannot (not flying, or already returning). O(1).
  bool command_return(std::int64_t now_ns);

  /// Stops the mission where it is; the next steps stream a hold at the current pose. Idempotent.
  /// O(1).
  void pause(std::int64_t now_ns);
  /// Continues the paused mission where it stopped, from a fresh plan. Idempotent. O(1).
  void resume(std::int64_t now_ns);
  [[nodiscard]] bool paused() const { return paused_; }

  /// The mission events of the last step (also pushed into CycleIo::events; events of commands
  /// between steps go to the ring only). Valid until the next step.
  [[nodiscard]] std::span<const core::MissionEvent> cycle_events() const {
    return planner_->mission().events().events();
  }
  /// The newest pose estimate the cycle took (valid once last_frame().have_pose).
  [[nodiscard]] const hal::PoseEstimate& pose() const { return pose_; }

  [[nodiscard]] const core::Planner& planner() const { return *planner_; }
  [[nodiscard]] core::MissionState state() const { return planner_->mission().state(); }
  [[nodiscard]] const TelemetryFrame& last_frame() const { return frame_; }
  /// The scan the planner last ran on (sensor frame) and where it was taken. Valid until the next
  /// plan; the planner's clearance index refers to it.
  [[nodiscard]] const hal::LidarScan& planned_scan() const { return scans_[planned_]; }
  [[nodiscard]] const core::Transform& planned_T_map_sensor() const { return T_map_sensor_planned_; }
  [[nodiscard]] const Health& health() const { return frame_.health; }

 private:
  void plan_on_scan(const core::MissionInput& in);
  void update_on_last_scan(const core::MissionInput& in);
  void publish(std::int64_t now_ns, const core::MissionOutput& out);
  void drain_events();
  void flush_command_events();
  void hold_at_vehicle();

  CycleConfig cfg_{};
  CycleIo io_{};
  std::unique_ptr<core::Planner> planner_;  // large: on the heap, allocated once
  // Two scan buffers: the source fills `incoming_` while the planner's clearance index still
  // refers to `planned_` (it indexes the sensor-frame points in place); a plan swaps them.
  std::array<hal::LidarScan, 2> scans_{};
  std::size_t incoming_ = 0;
  std::size_t planned_ = 1;
  std::array<hal::ImuSample, 64> imu_batch_{};
  bool deskew_on_ = false;
  core::ScanDeskew deskew_;
  bool scan_motion_valid_ = false;    // a pose was there when the incoming scan arrived
  core::DeskewMotion scan_motion_{};  // that pose: the incoming scan's reference time and motion
  std::uint64_t scans_not_deskewed_ = 0;
  hal::PoseEstimate pose_{};
  bool have_pose_ = false;
  bool have_scan_ = false;
  bool scan_pending_ = false;                                        // a scan arrived that the planner has not used yet
  core::Transform T_map_sensor_scan_ = core::Transform::Identity();  // incoming scan, at its arrival
  core::Transform T_map_sensor_planned_ = core::Transform::Identity();  // the planned scan's
  core::SensorTimes times_{};
  bool has_reference_ = false;
  // False when reference_ is a hold the cycle made itself (paused, pose reset, commanded return
  // before its first plan): it is not a view pose and reaching it is no capture.
  bool reference_is_view_ = false;
  // The mission's reference is a view pose of the step rule (MissionOutput::view_poses), not a
  // straight transit or return leg: only there is an image taken.
  bool reference_is_image_ = false;
  bool need_plan_ = false;  // plan on the next scan even though the reference is not reached
  bool paused_ = false;
  std::int64_t paused_since_ns_ = 0;
  std::uint64_t pose_resets_ = 0;
  core::ViewPose reference_{};
  std::int64_t reference_t_ns_ = 0;
  std::uint64_t cycle_ = 0;
  std::uint64_t reference_send_failures_ = 0;
  TelemetryFrame frame_{};
};

}  // namespace saflip::rt
