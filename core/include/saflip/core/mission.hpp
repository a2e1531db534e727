#pragma once
// The mission state machine (DESIGN 4.4) with safety (4.5) in the loop:
//
//   IDLE -> TRANSIT -> INSPECT -> RETURN -> DONE,  HOLD (no surface, stale sensor, safety veto),
//   ABORT (operator, or a RETURN that stays blocked).
//
// TRANSIT flies to W_1 surface-relative (the view step holds d_view and steps tangentially toward
// W_1), so "at a safe distance" is the planner's own stand-off; W_1 reached -> INSPECT toward W_2.
// From a take-off point far from the face (no surface of interest within d_view + step_max/2,
// where one view step could exceed step_max, and W_1's view pose farther than that) or below W_1's height,
// TRANSIT first climbs to W_1's height, then flies straight toward W_1's view pose (W_1 + d_view
// toward the start, level with W_1) in steps of step_max/2, the camera toward W_1; safety checks
// every reference (clearance against each scan, geofence, step), so a path it forbids holds with
// the reason, never flies through. Once the face is within reach the surface-relative approach
// takes over, for good (near the view pose with no surface: HOLD, no surface, as on the face).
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
// A pose estimate that is not finite (position or yaw) is refused at the boundary: counted
// (non_finite_poses()), the mission goes to HOLD with kNonFiniteInput and holds at the last finite
// pose it was given - never at the pose it refused. With no finite pose yet there is no reference to
// send (has_reference false: the autopilot keeps its own hover). The mission stays in HOLD while the
// pose is non-finite (no probe, no RETURN planned from it) and resumes as usual once it is finite.
// As a last line, a reference that is not finite is never published (has_reference false, counted).
//
// Between two landmark rows the mission sweeps back and forth one vertical step apart
// (boustrophedon, DESIGN 4.4): when the leg to W_t is vertical (W_t above or below W_t-1, within a
// horizontal step of it along the row - its depth does not count - and more than a vertical step
// d_vov away) and the leg before it was a row
// (W_t-2 to W_t-1 longer than a horizontal step, level), the rise is split into n climbs of at
// most the sweep spacing (n odd, so the last sweep ends where W_t is; sweep_spacing_m: the height
// from which a level image keeps gamma_V of its surface hits in the one above, on the face the row
// just flown saw - d_vov on a vertical face, less on one leaning back) and the mission flies the
// n - 1 sweeps in between over the row's extent, W_t-2 to W_t-1: climb, sweep to the other end,
// climb, sweep back, ... then the last climb reaches W_t. These intermediate targets are not
// landmarks (no landmark event); the sweep events mark each sweep. A climb is a vertical leg from
// its first step (the horizontal gate is a whole step, as in a vertical switch). The leg's view
// steps use the vertical overlap of its climb (1 - climb / (2 tan(beta/2) d_view), at least
// gamma_V), so each climb lands on its sweep's height.
// Crossing a bench crest: below it the sweeps hold d_view to the crest, above it to the face behind
// the berm, 8 m farther in - and an image 27 m from that face keeps about 0.55 of itself in one
// 20 m from it, however close the sweeps are in height. Only at z_t = berm + d_view sin(beta/2)
// does every position in between see the berm at the bottom of its image at d_view. So when a
// climb between sweeps would reach z_t of a berm seen (a floor within d_view + 1 m, above the
// route's lowest landmark, its height the mean over the sweep just flown), or the sweep just
// flown was at z_t, the mission climbs to z_t, then flies an even number of transition sweeps
// there with the crest and its face cut from the surface of interest: the first holds the upper
// face where the sweep below stood, each next one a constant ratio (at least 0.9) nearer, and the
// sweep above the last holds d_view; then the climb goes on. Each transition view pose flies at
// the height measured on the scan there (cut_clear_height_m over every point below it: the lowest
// height from which the berm is no nearer than d_view in the image), within half a vertical step
// of z_t.
// planner.rule: paper does not sweep (it flies to W_t as the paper's rule does).
//
// Landmark progress is judged at the vehicle's position each cycle (the first step's frame); the
// horizon predicts ahead with the same rule but never advances the landmark.
//
// Threading: one thread (the planner's). No allocation after init; no exceptions; O(N) queries per
// update.

#include <array>
#include <cstdint>
#include <limits>
#include <span>

#include "saflip/core/cut_clearance.hpp"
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
  /// True when the references are view poses from the step rule (DESIGN 4.1), where the camera
  /// holds d_view to the face; false for the straight legs of a far transit or RETURN and for a
  /// hold. Images are taken only at view poses.
  bool view_poses = false;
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

  /// The floor under the view (ScanProcessor): `near_floor_top_z_m`, the highest floor point the
  /// last scan saw nearer than d_view - kNearFloorMargin_m, and `view_floor_top_z_m`, the highest
  /// nearer than d_view + kNearFloorMargin_m; NaN for none. A near floor sets the bound: no view
  /// pose of saflip's rule goes lower than d_view sin(beta/2) above it, plus the capture tolerance
  /// (0.5 m) - lower, the floor fills the bottom of the image nearer than the face (a row drawn
  /// 6 m over a pit floor put the floor at 15.7 m in every image) and the image misses d_view
  /// however the vehicle stands. The bound stays while the floor is still seen within d_view + 1 m no more than
  /// kFloorHoldBand_m below it: from the bound's own height the floor is no longer near, and
  /// without the hold the vehicle sank back and climbed again every few seconds. A berm behind a
  /// bench crest held at d_view lies no nearer than the crest, so it never sets the bound; seen
  /// within d_view + 1 m above the lowest row, it is the berm a crest transition starts from. A
  /// landmark below the bound counts as reached at it. O(1), no allocation.
  void set_view_floor(double near_floor_top_z_m, double view_floor_top_z_m);

  /// During a bench-crest transition (below), the height under which the surface of interest is
  /// cut for the next scan: everything lower than it is not surface (the first crest and its
  /// face), NaN otherwise. The planner applies it as a ground band and reports it back with
  /// set_surface_cut_applied before update(). O(1).
  [[nodiscard]] double surface_cut_z_m() const;
  void set_surface_cut_applied(double cut_z_m) { cut_applied_z_m_ = cut_z_m; }
  /// The scan of the next update() (nullptr: none), valid for that update only. In a crest
  /// transition's sweeps each view pose flies at the lowest height from which the scan below it
  /// (the berm) stays out of the image's near range there, within half a vertical step of z_t.
  /// O(1).
  void set_scan_points(const ScanPoints* points) { scan_points_ = points; }
  /// The camera's side the mission sweeps toward, for the filter's cone to reach ahead on
  /// (ScanProcessor::process): +1 left, -1 right; 0 when not sweeping yet, outside TRANSIT and
  /// INSPECT, or under the paper's rule (whose cone never widens). O(1).
  [[nodiscard]] int travel_side() const {
    const bool sweeping = state_ == MissionState::kTransit || state_ == MissionState::kInspect;
    return sweeping && params_.view.rule != StepRule::kPaper ? sweep_h_ : 0;
  }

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
  /// The point the mission steers toward now: W_landmark, or an intermediate sweep's end.
  [[nodiscard]] Eigen::Vector3d current_target() const { return target(); }
  /// Intermediate sweep targets reached so far toward the current landmark, and in all.
  [[nodiscard]] std::uint32_t sweep_target() const { return sweep_target_; }
  [[nodiscard]] std::uint32_t sweep_targets() const { return sweep_targets_; }
  [[nodiscard]] const ViewPose& start_pose() const { return start_; }
  [[nodiscard]] MissionState held_state() const { return resume_state_; }
  /// Pose estimates refused as non-finite, since init.
  [[nodiscard]] std::uint32_t non_finite_poses() const { return non_finite_poses_; }
  /// References refused as non-finite at publication (should stay 0), since init.
  [[nodiscard]] std::uint32_t non_finite_references() const { return non_finite_references_; }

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
  void refuse_pose(const MissionInput& in);
  void guard_output();
  void enter_hold(const MissionInput& in, EventReason reason);
  void transition(MissionState to, EventReason reason, std::int64_t t_ns);
  void note_sweep(const Signs& s, std::int64_t t_ns);
  [[nodiscard]] SignRule rule_toward(const Eigen::Vector3d& target_map_m) const;
  void new_target() { directions_ = Signs{0, 0}; }
  void plan_sweeps();
  void update_leg_view();
  [[nodiscard]] double sweep_spacing_m() const;
  [[nodiscard]] const ViewParams& active_view() const;
  [[nodiscard]] bool plan_far_transit(const MissionInput& in, const NearestSource& surface);
  void maybe_start_transition(const MissionInput& in);
  void fly_transition_height(ViewStep& step, const SignRule& rule);
  [[nodiscard]] Eigen::Vector3d target() const;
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
  double floor_z_m_ = 0.0;  // the route's lowest landmark height: no view step goes below it
  double view_floor_z_m_ = -std::numeric_limits<double>::infinity();  // set_view_floor's bound
  double floor_top_z_m_ = std::numeric_limits<double>::quiet_NaN();   // the floor it holds above
  // The bench-crest transition (class comment).
  struct Transition {
    bool active = false;
    std::uint32_t phase = 0;  // 0: climb to z; 1..sweeps: sweep to alternating ends at z
    std::uint32_t sweeps = 0;
    double z_m = 0.0;        // z_t, from the berm seen when it started
    double sweep_z_m = 0.0;  // the height of the last view pose flown (the cut surface's clear height)
    double cut_z_m = 0.0;
    double d0_m = std::numeric_limits<double>::quiet_NaN();  // the upper face's distance at phase 1
    double ratio = 1.0;
    Eigen::Vector2d start_xy = Eigen::Vector2d::Zero();
    Eigen::Vector2d other_xy = Eigen::Vector2d::Zero();
  };
  Transition transition_{};
  double berm_top_z_m_ = std::numeric_limits<double>::quiet_NaN();  // a floor seen within d_view + 1 m
  static constexpr std::uint32_t kNoSweep = 0xFFFFFFFFU;
  std::uint32_t berm_sweep_ = kNoSweep;  // the sweep target berm_top_z_m_ is the mean over
  double berm_sum_m_ = 0.0;
  std::uint32_t berm_count_ = 0;
  double last_transition_z_m_ = -std::numeric_limits<double>::infinity();
  double cut_applied_z_m_ = std::numeric_limits<double>::quiet_NaN();
  const ScanPoints* scan_points_ = nullptr;
  bool force_sweep_event_ = false;  // the next horizontal step starts a new sweep (same height)
  ViewParams transition_view_{};
  double sweep_base_z_m_ = 0.0;  // the height the intermediate sweeps start from (plan_sweeps)
  std::uint32_t landmark_ = 0;
  bool return_direct_ = false;
  Sweep sweep_ = Sweep::kNone;
  Signs directions_{};      // of the last steps taken toward the current target (SignRule::h_direction)
  int sweep_h_ = 0;         // of the mission's last horizontal step (SignRule::sweep_h)
  int turn_direction_ = 0;  // of the last published step's turn in place (SignRule::turn_direction)
  // Intermediate sweeps before W_landmark_: 2 targets per sweep (climb, then sweep), n steps.
  static constexpr std::uint32_t kMaxRiseSteps = 63;
  std::uint32_t rise_steps_ = 0;
  ViewParams leg_view_{};  // params_.view with the leg's vertical overlap (rise_steps_ > 0)
  // The first full_climbs_ climbs of the leg are full_climb_m_ each, the rest rest_climb_m_.
  std::uint32_t full_climbs_ = 0;
  double full_climb_m_ = 0.0;
  double rest_climb_m_ = 0.0;
  // Sum and count of nu_x.z over the horizontal steps since the last landmark: the lean of the
  // face the row just flown saw (sweep_spacing_m).
  double lean_sum_ = 0.0;
  std::uint32_t lean_count_ = 0;
  std::uint32_t sweep_targets_ = 0;
  std::uint32_t sweep_target_ = 0;
  bool transit_near_ = false;  // TRANSIT has reached the face: surface-relative from here on
  bool has_finite_pose_ = false;
  ViewPose last_finite_pose_{};  // the last finite pose estimate: where a refused pose holds
  std::uint32_t non_finite_poses_ = 0;
  std::uint32_t non_finite_references_ = 0;
  Horizon horizon_{};
  MissionOutput out_{};
  EventBuffer events_{};
};

}  // namespace saflip::core
