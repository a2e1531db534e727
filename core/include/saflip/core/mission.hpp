#pragma once
// The mission state machine (DESIGN 4.4) with safety (4.5) in the loop:
//
//   IDLE -> TRANSIT -> INSPECT -> RETURN -> DONE,  HOLD (no surface, stale sensor, safety veto),
//   ABORT (operator, or a RETURN that stays blocked).
//
// TRANSIT flies to W_1 surface-relative (the view step holds d_view and steps tangentially toward
// W_1), so "at a safe distance" is the planner's own stand-off; W_1 reached -> INSPECT toward W_2.
// INSPECT sweeps toward W_j with the landmark sign rule (view_step.hpp: horizontal sweeps, then the
// vertical overlap switch), offsets measured in the face's tangent plane. After W_M: RETURN, first
// surface-relative toward the start position (tangential offsets), then straight steps of at most
// step_max to the start pose; DONE within return_tolerance of it. Without a surface RETURN uses the
// straight steps only (safety still checks every one).
//
// HOLD hovers at the pose where it began and remembers the state it interrupted. It resumes when
// the cause has cleared (sensors fresh again; a surface again; a horizon safety accepts), goes to
// RETURN after hold_timeout (or at once after a no-surface hold with on_no_surface: return), and to
// ABORT if the interrupted state was RETURN itself.
//
// Landmark progress is judged at the vehicle's position each cycle (the first step's frame); the
// horizon predicts ahead with the same rule but never advances the landmark.
//
// Threading: one thread (the planner's). No allocation after init; no exceptions; O(N) queries per
// update.

#include <array>
#include <cstdint>
#include <span>

#include "saflip/core/horizon.hpp"
#include "saflip/core/mission_events.hpp"
#include "saflip/core/nearest_source.hpp"
#include "saflip/core/planner_params.hpp"
#include "saflip/core/safety.hpp"

namespace saflip::core {

struct MissionRoute {
  static constexpr std::uint32_t kMaxWaypoints = 256;
  std::array<Eigen::Vector3d, kMaxWaypoints> waypoints_map_m{};
  std::uint32_t count = 0;

  /// Appends a waypoint; false when full. O(1).
  bool add(const Eigen::Vector3d& w_map_m) {
    if (count >= kMaxWaypoints) {
      return false;
    }
    waypoints_map_m[count++] = w_map_m;
    return true;
  }
};

struct MissionInput {
  std::int64_t t_ns = 0;
  ViewPose vehicle{};
  SensorTimes sensors{};
};

struct MissionOutput {
  MissionState state = MissionState::kIdle;
  /// False in IDLE (nothing to fly). Otherwise the reference to send: the first element of an
  /// accepted horizon, or the hold pose.
  bool has_reference = false;
  ViewPose reference{};
  /// The references behind `reference` (an accepted horizon, or the hold pose repeated N times).
  std::array<ViewPose, kMaxHorizon> references{};
  std::uint32_t reference_count = 0;
  /// The last candidate horizon and what safety said about it (also when refused).
  SafetyVerdict verdict{};
  StaleSensor stale = StaleSensor::kNone;
  StepStatus surface = StepStatus::kOk;
  std::uint32_t landmark = 0;  // current target (0-based)

  [[nodiscard]] std::span<const ViewPose> accepted() const { return {references.data(), reference_count}; }
};

class Mission {
 public:
  /// Takes the route and parameters. False (mission unusable) on an empty route or parameters
  /// core::check refuses. No allocation (the object is large: keep it static or on the heap).
  bool init(const MissionRoute& route, const PlannerParams& params);

  /// IDLE -> TRANSIT; the vehicle pose becomes the start pose RETURN flies back to. Ignored
  /// outside IDLE (returns false).
  bool start(std::int64_t t_ns, const ViewPose& vehicle);
  /// Any state but DONE -> ABORT.
  void abort(std::int64_t t_ns);
  /// TRANSIT, INSPECT or a HOLD that did not interrupt RETURN -> RETURN (reason kCommandedReturn):
  /// the flight software's failsafe when it loses the autopilot's heartbeat. False elsewhere
  /// (already returning, DONE, ABORT, IDLE). O(1).
  bool command_return(std::int64_t t_ns);
  /// Moves the mission's own clock (the hold start) forward by dt_ns: the flight software paused
  /// the mission for dt_ns (the autopilot had taken control) and that time must not count toward
  /// hold_timeout. O(1).
  void shift_clock(std::int64_t dt_ns);
  /// Back to IDLE, events kept (tests and benchmarks re-run a mission).
  void reset();

  /// One planning cycle. `surface`: the surface of interest; `all_points`: every point of the
  /// same scan (safety's clearance set). No allocation; O(N) queries.
  const MissionOutput& update(const MissionInput& in, const NearestSource& surface, const NearestSource& all_points);

  [[nodiscard]] MissionState state() const { return state_; }
  [[nodiscard]] const MissionOutput& output() const { return out_; }
  /// The last view horizon computed (for logs and drawings).
  [[nodiscard]] const Horizon& horizon() const { return horizon_; }
  [[nodiscard]] EventBuffer& events() { return events_; }
  [[nodiscard]] const EventBuffer& events() const { return events_; }
  [[nodiscard]] std::uint32_t landmark() const { return landmark_; }
  [[nodiscard]] const ViewPose& start_pose() const { return start_; }
  [[nodiscard]] MissionState held_state() const { return resume_state_; }

 private:
  enum class Sweep : std::uint8_t { kNone, kHorizontal, kVertical };
  struct Attempt {
    bool ok = false;
    EventReason hold_reason = EventReason::kNoSurface;
  };

  Attempt plan_active(const MissionInput& in, const NearestSource& surface, const NearestSource& all_points);
  Attempt plan_toward_landmark(const MissionInput& in, const NearestSource& surface);
  Attempt plan_return(const MissionInput& in, const NearestSource& surface);
  void plan_straight(const ViewPose& from, const Eigen::Vector3d& target, double yaw_rad);
  void publish_horizon(std::int64_t t_ns);
  void hold_here(const ViewPose& pose);
  void enter_hold(const MissionInput& in, EventReason reason);
  void transition(MissionState to, EventReason reason, std::int64_t t_ns);
  void note_sweep(const Signs& s, std::int64_t t_ns);
  [[nodiscard]] SignRule rule_toward(const Eigen::Vector3d& target_map_m) const;
  void new_target() { directions_ = Signs{0, 0}; }
  void emit(EventReason reason, std::int64_t t_ns);

  MissionRoute route_{};
  PlannerParams params_{};
  bool ready_ = false;
  MissionState state_ = MissionState::kIdle;
  MissionState resume_state_ = MissionState::kIdle;
  EventReason hold_cause_ = EventReason::kNoSurface;
  std::int64_t hold_since_ns_ = 0;
  ViewPose hold_pose_{};
  ViewPose start_{};
  std::uint32_t landmark_ = 0;
  bool return_direct_ = false;
  Sweep sweep_ = Sweep::kNone;
  Signs directions_{};  // of the last steps taken toward the current target (SignRule::h_direction)
  int sweep_h_ = 0;     // of the mission's last horizontal step (SignRule::sweep_h)
  Horizon horizon_{};
  MissionOutput out_{};
  EventBuffer events_{};
};

}  // namespace saflip::core
