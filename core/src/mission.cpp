#include "saflip/core/mission.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "saflip/core/frames.hpp"

namespace saflip::core {
namespace {

bool finite_pose(const ViewPose& p) {
  return p.p_map_m.allFinite() && std::isfinite(p.yaw_rad);
}

// The distance ratio between consecutive crest-transition sweeps: the farther image keeps about
// its square of itself in the nearer, 0.81 at 0.9.
constexpr double kTransitionRatio = 0.9;

// Height of a level image's footprint on a vertical face at d_view.
double footprint_height_m(const ViewParams& v) {
  return 2.0 * std::tan(v.vfov_rad / 2.0) * v.d_view_m;
}

}  // namespace

const char* to_string(MissionState s) {
  switch (s) {
    case MissionState::kIdle:
      return "IDLE";
    case MissionState::kTransit:
      return "TRANSIT";
    case MissionState::kInspect:
      return "INSPECT";
    case MissionState::kHold:
      return "HOLD";
    case MissionState::kReturn:
      return "RETURN";
    case MissionState::kDone:
      return "DONE";
    case MissionState::kAbort:
      return "ABORT";
  }
  return "UNKNOWN";
}

const char* to_string(EventReason r) {
  switch (r) {
    case EventReason::kStarted:
      return "started";
    case EventReason::kFirstLandmarkReached:
      return "first landmark reached";
    case EventReason::kLandmarkReached:
      return "landmark reached";
    case EventReason::kVerticalSwitch:
      return "vertical overlap switch";
    case EventReason::kHorizontalSweep:
      return "horizontal sweep";
    case EventReason::kAllLandmarksReached:
      return "all landmarks reached";
    case EventReason::kReturnApproach:
      return "return: direct approach to start";
    case EventReason::kReturnComplete:
      return "returned to start";
    case EventReason::kNoSurface:
      return "no surface of interest";
    case EventReason::kSafetyVeto:
      return "safety veto";
    case EventReason::kStaleSensor:
      return "stale sensor";
    case EventReason::kResumed:
      return "resumed";
    case EventReason::kHoldTimeout:
      return "hold timeout";
    case EventReason::kNoSurfaceReturn:
      return "no surface: return";
    case EventReason::kReturnBlocked:
      return "return blocked";
    case EventReason::kOperatorAbort:
      return "operator abort";
    case EventReason::kNonFiniteInput:
      return "non-finite pose estimate";
    case EventReason::kCommandedReturn:
      return "commanded return";
  }
  return "unknown";
}

bool Mission::init(const MissionRoute& route, const PlannerParams& params) {
  route_ = route;
  params_ = params;
  ready_ = route.count > 0 && route.count <= MissionRoute::kMaxWaypoints && check(params) == ParamsCheck::kOk;
  floor_z_m_ = std::numeric_limits<double>::infinity();
  for (std::uint32_t i = 0; ready_ && i < route.count; ++i) {
    ready_ = route.waypoints_map_m[i].allFinite();
    floor_z_m_ = std::min(floor_z_m_, route.waypoints_map_m[i].z());
  }
  non_finite_poses_ = 0;
  non_finite_references_ = 0;
  reset();
  return ready_;
}

void Mission::reset() {
  state_ = MissionState::kIdle;
  resume_state_ = MissionState::kIdle;
  hold_cause_ = EventReason::kNoSurface;
  hold_since_ns_ = 0;
  landmark_ = 0;
  return_direct_ = false;
  sweep_ = Sweep::kNone;
  directions_ = Signs{0, 0};
  sweep_h_ = 0;
  turn_direction_ = 0;
  rise_steps_ = 0;
  sweep_targets_ = 0;
  sweep_target_ = 0;
  transit_near_ = false;
  view_floor_z_m_ = -std::numeric_limits<double>::infinity();
  floor_top_z_m_ = std::numeric_limits<double>::quiet_NaN();
  transition_ = Transition{};
  berm_top_z_m_ = std::numeric_limits<double>::quiet_NaN();
  berm_sweep_ = kNoSweep;
  last_transition_z_m_ = -std::numeric_limits<double>::infinity();
  cut_applied_z_m_ = std::numeric_limits<double>::quiet_NaN();
  force_sweep_event_ = false;
  sweep_base_z_m_ = 0.0;
  lean_sum_ = 0.0;
  lean_count_ = 0;
  has_finite_pose_ = false;
  horizon_.size = 0;
  out_.state = MissionState::kIdle;
  out_.has_reference = false;
  out_.reference_count = 0;
  out_.view_poses = false;
  out_.verdict = SafetyVerdict{};
  out_.stale = StaleSensor::kNone;
  out_.surface = StepStatus::kOk;
  out_.landmark = 0;
}

bool Mission::start(std::int64_t t_ns, const ViewPose& vehicle) {
  if (!ready_ || state_ != MissionState::kIdle || !finite_pose(vehicle)) {
    return false;
  }
  start_ = vehicle;
  has_finite_pose_ = true;
  last_finite_pose_ = vehicle;
  landmark_ = 0;
  new_target();
  transition(MissionState::kTransit, EventReason::kStarted, t_ns);
  return true;
}

void Mission::abort(std::int64_t t_ns) {
  if (state_ == MissionState::kDone || state_ == MissionState::kAbort) {
    return;
  }
  transition(MissionState::kAbort, EventReason::kOperatorAbort, t_ns);
  out_.has_reference = false;
  out_.reference_count = 0;
}

bool Mission::command_return(std::int64_t t_ns) {
  const bool flying = state_ == MissionState::kTransit || state_ == MissionState::kInspect ||
                      (state_ == MissionState::kHold && resume_state_ != MissionState::kReturn);
  if (!flying) {
    return false;
  }
  return_direct_ = false;
  new_target();
  transition(MissionState::kReturn, EventReason::kCommandedReturn, t_ns);
  return true;
}

void Mission::set_view_floor(double near_floor_top_z_m, double view_floor_top_z_m) {
  // The capture tolerance (DESIGN 7.1): a vehicle that stands within it of the view pose still
  // keeps the floor out of the image's near range.
  constexpr double kCaptureTolerance_m = 0.5;
  // The held floor is the same floor while the scan sees one within d_view + 1 m no lower than
  // this under it (the pit floor's own roughness is 0.3 m).
  constexpr double kFloorHoldBand_m = 1.0;
  // A floor at about d_view: a berm behind a crest, maybe. Its height is the mean over the sweep
  // just flown (sweep targets are odd while sweeping): the highest point of one scan swung 0.9 m
  // with a 0.5 m rough berm's bumps, and a climb judged on one such scan to fall short of z_t
  // flew its sweep across the crest (side overlap 0.53).
  if (!transition_.active && sweep_target_ % 2 == 1) {
    if (berm_sweep_ != sweep_target_) {
      berm_sweep_ = sweep_target_;
      berm_sum_m_ = 0.0;
      berm_count_ = 0;
      berm_top_z_m_ = std::numeric_limits<double>::quiet_NaN();
    }
    if (!std::isfinite(near_floor_top_z_m) && std::isfinite(view_floor_top_z_m)) {
      berm_sum_m_ += view_floor_top_z_m;
      ++berm_count_;
      berm_top_z_m_ = berm_sum_m_ / static_cast<double>(berm_count_);
    }
  }
  if (std::isfinite(near_floor_top_z_m)) {
    floor_top_z_m_ = near_floor_top_z_m;
  } else if (!(std::isfinite(view_floor_top_z_m) && view_floor_top_z_m >= floor_top_z_m_ - kFloorHoldBand_m)) {
    floor_top_z_m_ = std::numeric_limits<double>::quiet_NaN();
  }
  view_floor_z_m_ =
      std::isfinite(floor_top_z_m_)
          ? floor_top_z_m_ + params_.view.d_view_m * std::sin(params_.view.vfov_rad / 2.0) + kCaptureTolerance_m
          : -std::numeric_limits<double>::infinity();
}

void Mission::shift_clock(std::int64_t dt_ns) {
  hold_since_ns_ += dt_ns;
}

void Mission::emit(EventReason reason, std::int64_t t_ns) {
  MissionEvent e;
  e.state = state_;
  e.reason = reason;
  e.t_ns = t_ns;
  e.landmark = landmark_;
  if (reason == EventReason::kSafetyVeto) {
    e.veto = out_.verdict.reason;
  }
  if (reason == EventReason::kStaleSensor) {
    e.stale = out_.stale;
  }
  events_.push(e);
}

void Mission::transition(MissionState to, EventReason reason, std::int64_t t_ns) {
  state_ = to;
  emit(reason, t_ns);
}

void Mission::hold_here(const ViewPose& pose) {
  if (!finite_pose(pose)) {
    // Only reachable through a pose never checked: nothing is better than a NaN reference.
    out_.has_reference = false;
    out_.reference_count = 0;
    return;
  }
  const std::uint32_t n = std::min(params_.view.horizon, kMaxHorizon);
  for (std::uint32_t k = 0; k < n; ++k) {
    out_.references[k] = pose;
  }
  out_.reference_count = n;
  out_.reference = pose;
  out_.has_reference = true;
  out_.view_poses = false;
}

void Mission::enter_hold(const MissionInput& in, EventReason reason) {
  resume_state_ = state_;
  hold_cause_ = reason;
  hold_since_ns_ = in.t_ns;
  hold_pose_ = in.vehicle;
  transition(MissionState::kHold, reason, in.t_ns);
  hold_here(hold_pose_);
}

void Mission::refuse_pose(const MissionInput& in) {
  ++non_finite_poses_;
  out_.verdict = SafetyVerdict{};
  switch (state_) {
    case MissionState::kTransit:
    case MissionState::kInspect:
    case MissionState::kReturn:
      resume_state_ = state_;
      hold_cause_ = EventReason::kNonFiniteInput;
      hold_since_ns_ = in.t_ns;
      transition(MissionState::kHold, EventReason::kNonFiniteInput, in.t_ns);
      if (has_finite_pose_) {
        hold_pose_ = last_finite_pose_;
        hold_here(hold_pose_);
      } else {
        out_.has_reference = false;
        out_.reference_count = 0;
      }
      break;
    case MissionState::kHold:
    case MissionState::kDone:
      // Keep holding where the hold began (a finite pose); no probe and no RETURN from a NaN.
      hold_here(hold_pose_);
      break;
    case MissionState::kIdle:
    case MissionState::kAbort:
      out_.has_reference = false;
      out_.reference_count = 0;
      break;
  }
}

void Mission::guard_output() {
  bool finite = !out_.has_reference || finite_pose(out_.reference);
  for (std::uint32_t k = 0; finite && out_.has_reference && k < out_.reference_count; ++k) {
    finite = finite_pose(out_.references[k]);
  }
  if (!finite) {
    ++non_finite_references_;
    out_.has_reference = false;
    out_.reference_count = 0;
  }
}

void Mission::note_sweep(const Signs& s, std::int64_t t_ns) {
  Sweep now = sweep_;
  if (s.h != 0) {
    now = Sweep::kHorizontal;
  } else if (s.v != 0) {
    now = Sweep::kVertical;
  }
  if (sweep_ == Sweep::kHorizontal && now == Sweep::kVertical) {
    emit(EventReason::kVerticalSwitch, t_ns);
  } else if (now == Sweep::kHorizontal && (sweep_ == Sweep::kVertical || force_sweep_event_)) {
    // A new sweep also when one begins at the height of the last (a crest transition's).
    emit(EventReason::kHorizontalSweep, t_ns);
  }
  if (now == Sweep::kHorizontal) {
    force_sweep_event_ = false;
  }
  sweep_ = now;
}

void Mission::plan_straight(const ViewPose& from, const Eigen::Vector3d& target, double yaw_rad) {
  const std::uint32_t n = std::min(params_.view.horizon, kMaxHorizon);
  // Half of step_max per step: well inside the limit safety enforces, whatever the rounding.
  const double step_m = 0.5 * params_.safety.step_max_m;
  Eigen::Vector3d p = from.p_map_m;
  for (std::uint32_t k = 0; k < n; ++k) {
    const Eigen::Vector3d to_go = target - p;
    const double remaining = to_go.norm();
    if (remaining > step_m) {
      p += to_go * (step_m / remaining);
    } else {
      p = target;
    }
    out_.references[k] = ViewPose{p, yaw_rad};
  }
  out_.reference_count = n;
  out_.view_poses = false;
  horizon_.size = 0;
}

SignRule Mission::rule_toward(const Eigen::Vector3d& target_map_m) const {
  SignRule rule = SignRule::toward(target_map_m, params_.mission.locality_radius_m);
  // A climb between sweeps is a vertical leg from its first step: at the end of a sweep the
  // vehicle may stand up to a step past the end, and the 19 m depth of the row's landmarks leaks
  // into the horizontal offset through the face's rough direction (2.9 m at a 70 deg face's
  // end): the half-step gate took that for a sweep, and the climb was flown as a horizontal step
  // that slid up, half a climb and one station out of line with the sweep below.
  const bool climbing = transition_.active ? transition_.phase == 0 : rise_steps_ > 0 && sweep_target_ % 2 == 0;
  rule.vertical_phase = sweep_ == Sweep::kVertical || climbing;
  rule.h_direction = directions_.h;
  rule.v_direction = directions_.v;
  rule.sweep_h = sweep_h_;
  rule.turn_direction = turn_direction_;
  rule.paper = params_.view.rule == StepRule::kPaper;
  // In a crest transition's sweeps the cut surface's clear height (fly_transition_height) keeps
  // the berm out of the image's near range, exactly: the floor bound, held from the berm seen
  // nearer than d_view - 1 m before the cut, put every image a metre above it (the berm 22 m away).
  const bool cut_sweep = transition_.active && transition_.phase > 0;
  rule.min_z_m = rule.paper || cut_sweep ? floor_z_m_ : std::max(floor_z_m_, view_floor_z_m_);
  return rule;
}

void Mission::publish_horizon(std::int64_t t_ns) {
  const Signs& taken = horizon_.steps[0].decision.signs;
  note_sweep(taken, t_ns);
  turn_direction_ = horizon_.steps[0].turn_sign;
  if (state_ == MissionState::kInspect && taken.h != 0) {
    lean_sum_ += horizon_.steps[0].frame.nu_x.z();
    ++lean_count_;
  }
  if (taken.h != 0) {
    directions_.h = taken.h;
    sweep_h_ = taken.h;
  } else if (taken.v != 0) {
    directions_.v = taken.v;
  }
  for (std::uint32_t k = 0; k < horizon_.size; ++k) {
    out_.references[k] = horizon_.steps[k].ref;
  }
  out_.reference_count = horizon_.size;
  out_.view_poses = true;
}

void Mission::plan_sweeps() {
  rise_steps_ = 0;
  sweep_targets_ = 0;
  sweep_target_ = 0;
  // The spacing is that of the face the row just flown saw; the next row starts its own count.
  const double spacing_m = sweep_spacing_m();
  lean_sum_ = 0.0;
  lean_count_ = 0;
  berm_top_z_m_ = std::numeric_limits<double>::quiet_NaN();
  berm_sweep_ = kNoSweep;
  if (params_.view.rule == StepRule::kPaper || landmark_ < 2 || landmark_ >= route_.count) {
    return;
  }
  const Eigen::Vector3d& a = route_.waypoints_map_m[landmark_ - 2];
  const Eigen::Vector3d& b = route_.waypoints_map_m[landmark_ - 1];
  const Eigen::Vector3d& c = route_.waypoints_map_m[landmark_];
  const double d_hov = horizontal_step_m(params_.view, params_.view.d_view_m);
  const double d_vov = vertical_step_m(params_.view, params_.view.d_view_m);
  const Eigen::Vector2d row = (b - a).head<2>();
  const double row_m = row.norm();
  // Along the row only: the next row may lie deeper (on the bench behind the berm), which the
  // sweeps never follow (DESIGN 4.4: depth is what the planner must not follow).
  const double along_m = row_m > 0.0 ? std::abs((c - b).head<2>().dot(row) / row_m) : 0.0;
  // From the height the row was flown at: no lower than the view floor allows (set_view_floor).
  sweep_base_z_m_ = std::max({b.z(), floor_z_m_, view_floor_z_m_});
  const double rise_m = c.z() - sweep_base_z_m_;
  if (!(row_m > d_hov && std::abs(b.z() - a.z()) <= d_vov && along_m <= d_hov && std::abs(rise_m) > d_vov)) {
    return;
  }
  // n odd (the last intermediate sweep ends at b's end, below or above c), at least 3, and the
  // fewest sweeps whose spacing |rise|/n loses at most 0.01 of side overlap against the sweep
  // spacing (overlap is 1 - spacing / footprint). Strictly "at most d_vov" rounded a 10 m rise up
  // to 5 sweeps of 2 m (0.88 measured against gamma_V 0.8) for 3.33 m against 3.31. The spacing
  // itself is the height between two images from which the lower one keeps gamma_V of its rows in
  // the upper one (sweep_spacing_m).
  const double footprint_m = footprint_height_m(params_.view);
  const double steps = std::ceil(std::abs(rise_m) / (spacing_m + 0.01 * footprint_m));
  const double odd = std::max(3.0, std::fmod(steps, 2.0) == 0.0 ? steps + 1.0 : steps);
  static_assert(kMaxRiseSteps % 2 == 1);
  auto n = static_cast<std::uint32_t>(std::min(odd, double{kMaxRiseSteps}));
  rise_steps_ = n;
  sweep_targets_ = 2 * (n - 1);
  // Evenly spaced, unless the odd count forced a climb the rise did not need and the even climbs
  // fell well below the spacing: an 8 m rise in 3 climbs of 2.67 m overlapped 0.86, past
  // gamma_V's tolerance on every pair. Then the majority of climbs are one spacing and the rest
  // share what is left: most adjacent sweeps overlap by gamma_V and the few others more.
  const double rise_abs_m = std::abs(rise_m);
  const double even_m = rise_abs_m / static_cast<double>(n);
  const std::uint32_t majority = (n + 1) / 2;
  full_climbs_ = n;
  full_climb_m_ = even_m;
  rest_climb_m_ = even_m;
  if (even_m < 0.9 * spacing_m && static_cast<double>(majority) * spacing_m <= rise_abs_m) {
    full_climbs_ = majority;
    full_climb_m_ = spacing_m;
    rest_climb_m_ = (rise_abs_m - static_cast<double>(majority) * spacing_m) / static_cast<double>(n - majority);
  }
  update_leg_view();
}

double Mission::sweep_spacing_m() const {
  // The camera looks level (roll and pitch references are zero); the face leans back at phi from
  // the horizontal, c = cot(phi), and two sweeps `s` apart both hold d_view, so the upper camera
  // stands s up and s c nearer the rock. A ray at image coordinates (u, t) (tangents, pinhole:
  // the image's rows and columns are even in them) meets the face at range
  // lambda(t) = L / (1 - t c), L = d_view / sin(phi) the level distance, height lambda t. The
  // upper image keeps the lower image's rows from t_min up, where its own bottom row meets the
  // face (height s + z(-T), T = tan(beta/2)), and of each row only the columns within its own
  // narrower footprint: 1 - s c / lambda(t) of them. The spacing is the s whose kept share,
  // (1/2T) * integral_{t_min}^{T} (1 - s c / lambda(t)) dt, is gamma_V. On a vertical face that
  // is d_vov; on a 70 deg face 2.33 m (rows alone gave 2.81 m, and the flown pairs overlapped
  // 0.76 instead of 0.80 - the columns lost are the difference); the other way round (the upper
  // image first) keeps every column, so this is the lesser overlap of the two. phi is the mean
  // direction to the nearest point over the row just flown (nu_x.z = -cos(phi)); none flown:
  // vertical.
  const double T = std::tan(params_.view.vfov_rad / 2.0);
  const double cos_phi = lean_count_ > 0 ? std::clamp(-lean_sum_ / static_cast<double>(lean_count_), 0.0, 0.9) : 0.0;
  const double sin_phi = std::sqrt(1.0 - cos_phi * cos_phi);
  const double c = cos_phi / sin_phi;
  const double level_m = params_.view.d_view_m / sin_phi;
  const auto z_of_t = [&](double t) { return level_m * t / (1.0 - t * c); };
  const auto t_of_z = [&](double z) { return z / (level_m + z * c); };
  const auto kept = [&](double s) {
    const double t_min = t_of_z(s + z_of_t(-T));
    if (!(t_min < T)) {
      return 0.0;
    }
    const double rows = T - t_min;
    const double lost = (s * c / level_m) * (rows - 0.5 * c * (T * T - t_min * t_min));
    return (rows - lost) / (2.0 * T);
  };
  // kept() falls from 1 at s = 0 to 0 at one footprint: bisect (60 halvings reach double precision).
  double lo = 0.0;
  double hi = footprint_height_m(params_.view) / sin_phi;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (kept(mid) > params_.view.gamma_v ? lo : hi) = mid;
  }
  return lo;
}

void Mission::update_leg_view() {
  // The view step climbs a whole d_vov: each climb flies with the vertical overlap whose step is
  // that climb's spacing (never less overlap than gamma_V), and every sweep lands on its height.
  const std::uint32_t climb = std::min(sweep_target_ / 2 + 1, rise_steps_);
  const double climb_m = climb <= full_climbs_ ? full_climb_m_ : rest_climb_m_;
  leg_view_ = params_.view;
  leg_view_.gamma_v = std::clamp(1.0 - climb_m / footprint_height_m(params_.view), params_.view.gamma_v, 0.99);
}

const ViewParams& Mission::active_view() const {
  if (transition_.active && transition_.phase > 0) {
    return transition_view_;
  }
  return rise_steps_ > 0 ? leg_view_ : params_.view;
}

double Mission::surface_cut_z_m() const {
  return transition_.active && transition_.phase > 0 ? transition_.cut_z_m : std::numeric_limits<double>::quiet_NaN();
}

void Mission::maybe_start_transition(const MissionInput& in) {
  // rise_steps_ is 0 under the paper's rule (no sweeps), so it never starts a transition.
  if (transition_.active || rise_steps_ == 0 || sweep_target_ % 2 != 0 || !std::isfinite(berm_top_z_m_)) {
    return;
  }
  const double z = in.vehicle.p_map_m.z();
  const double rise_m = params_.view.d_view_m * std::sin(params_.view.vfov_rad / 2.0);
  // z_t from the floor seen: the crest's rounded edge, up to a metre under the berm proper; each
  // transition view pose's own height is measured (fly_transition_height). Measured from the
  // sweep below, the same clearance is the crest's, d_view away: the berm behind it is farther.
  const double z_t = berm_top_z_m_ + rise_m;
  const Eigen::Vector3d climb = target();
  const bool berm_between_rows = berm_top_z_m_ > floor_z_m_ + 1.0 && berm_top_z_m_ < z - 1.0;
  // The climb reaches z_t (a climb short of it flies its sweep first, so the sweep below the
  // transition is no more than one spacing under it), or the sweep just flown was at z_t (within
  // the capture tolerance): that sweep held d_view to the crest, and the climb alone would join
  // it to the upper face.
  const bool reaches_z_t = z < z_t + 0.5 && climb.z() > z_t - 0.1 && climb.z() > z + 0.5;
  if (!berm_between_rows || !reaches_z_t || !(z_t > last_transition_z_m_ + 2.0)) {
    return;
  }
  const Eigen::Vector2d far = route_.waypoints_map_m[landmark_ - 2].head<2>();
  const Eigen::Vector2d near = route_.waypoints_map_m[landmark_ - 1].head<2>();
  transition_ = Transition{};
  transition_.active = true;
  transition_.z_m = z_t;
  transition_.sweep_z_m = z_t;
  transition_.cut_z_m = berm_top_z_m_ + 1.0;
  transition_.start_xy = climb.head<2>();
  transition_.other_xy = (transition_.start_xy - near).norm() <= (transition_.start_xy - far).norm() ? far : near;
  new_target();
}

void Mission::fly_transition_height(ViewStep& step, const SignRule& rule) {
  if (scan_points_ == nullptr || !std::isfinite(cut_applied_z_m_)) {
    return;
  }
  // The berm's bumps and the pit's curve move the height along the sweep. Half a vertical step
  // bounds what one stray return can do.
  const ViewPose& ref = step.ref;
  // Every point below the view pose: the upper face it holds at d_k >= d_view does not bind.
  const double z_m = scan_points_->clear_height_m(ref.p_map_m.head<2>(), ref.yaw_rad + params_.view.camera_yaw_rad,
                                                  params_.view, ref.p_map_m.z());
  if (!std::isfinite(z_m)) {
    return;  // nothing below near the image: the height it has
  }
  const double band_m = 0.5 * vertical_step_m(params_.view, params_.view.d_view_m);
  transition_.sweep_z_m = std::clamp(z_m, transition_.z_m - band_m, transition_.z_m + band_m);
  step.ref.p_map_m.z() = std::max(transition_.sweep_z_m, rule.min_z_m);
}

Eigen::Vector3d Mission::target() const {
  if (transition_.active) {
    const bool other = transition_.phase % 2 == 1;
    const Eigen::Vector2d& xy = other ? transition_.other_xy : transition_.start_xy;
    return Eigen::Vector3d(xy.x(), xy.y(), transition_.phase == 0 ? transition_.z_m : transition_.sweep_z_m);
  }
  if (sweep_target_ >= sweep_targets_) {
    return route_.waypoints_map_m[landmark_];
  }
  const Eigen::Vector3d& far = route_.waypoints_map_m[landmark_ - 2];
  const Eigen::Vector3d& near = route_.waypoints_map_m[landmark_ - 1];
  const Eigen::Vector3d& next = route_.waypoints_map_m[landmark_];
  const std::uint32_t sweep = sweep_target_ / 2 + 1;  // 1 .. n - 1
  const bool climb = sweep_target_ % 2 == 0;
  // Sweep k ends at the far end when k is odd; a climb starts where the sweep before it ended.
  const std::uint32_t ends_sweep = climb ? sweep - 1 : sweep;
  const Eigen::Vector3d& end = ends_sweep % 2 == 1 ? far : near;
  const double full = static_cast<double>(std::min(sweep, full_climbs_));
  const double rest = static_cast<double>(sweep > full_climbs_ ? sweep - full_climbs_ : 0U);
  const double climbed_m = full * full_climb_m_ + rest * rest_climb_m_;
  const double z = sweep_base_z_m_ + (next.z() >= sweep_base_z_m_ ? climbed_m : -climbed_m);
  return Eigen::Vector3d(end.x(), end.y(), z);
}

bool Mission::plan_far_transit(const MissionInput& in, const NearestSource& surface) {
  const Eigen::Vector3d& w = route_.waypoints_map_m[0];
  // W_1's view pose: d_view from W_1 toward where the vehicle started, level with W_1.
  Eigen::Vector3d away = start_.p_map_m - w;
  away.z() = 0.0;
  const double n = away.norm();
  const Eigen::Vector3d dir = n > kMinSurfaceDistance_m
                                  ? Eigen::Vector3d(away / n)
                                  : Eigen::Vector3d(-std::cos(start_.yaw_rad), -std::sin(start_.yaw_rad), 0.0);
  const Eigen::Vector3d view = w + dir * params_.view.d_view_m;
  const Eigen::Vector3d& x = in.vehicle.p_map_m;
  // Climb first: from the ground (or low) the nearest surface is the ground the vehicle took off from.
  const bool climb = x.z() < view.z() - params_.mission.return_tolerance_m;
  // The face within reach: one view step (d_insp plus a tangential step) stays inside step_max,
  // and the surface-relative approach takes over (for good).
  const double reach_m = params_.view.d_view_m + 0.5 * params_.safety.step_max_m;
  const ViewStep probe = view_step(surface, in.vehicle, nullptr, rule_toward(w), params_.view);
  const bool face_in_reach = probe.status == StepStatus::kOk && probe.frame.d_m <= reach_m;
  // Near the view pose with no surface (a gap in the face, a range limit) the surface decides
  // too: no surface -> HOLD, as anywhere on the face. A face seen but farther than reach (it has
  // receded) is approached straight up to the view pose itself.
  const double to_view_m = (x - view).norm();
  const bool no_surface_near_view = probe.status != StepStatus::kOk && to_view_m <= reach_m;
  if (!climb && (face_in_reach || no_surface_near_view || to_view_m <= params_.mission.return_tolerance_m)) {
    transit_near_ = true;
    return false;
  }
  out_.surface = probe.status;
  const Eigen::Vector3d target = climb ? Eigen::Vector3d(x.x(), x.y(), view.z()) : view;
  const Eigen::Vector3d look = w - x;
  const double yaw = std::hypot(look.x(), look.y()) > kMinSurfaceDistance_m
                         ? wrap_pi(std::atan2(look.y(), look.x()) - params_.view.camera_yaw_rad)
                         : in.vehicle.yaw_rad;
  plan_straight(in.vehicle, target, yaw);
  return true;
}

Mission::Attempt Mission::plan_toward_landmark(const MissionInput& in, const NearestSource& surface) {
  if (state_ == MissionState::kTransit && !transit_near_ && plan_far_transit(in, surface)) {
    return Attempt{true, EventReason::kNoSurface};
  }
  SignRule rule;
  // The first step is also the horizon's first: it is planned once and the horizon extended.
  ViewStep& first = horizon_.steps[0];
  // Each pass either breaks or advances the target, so the loop ends within the landmarks and
  // their intermediate sweep targets + 1 passes.
  const std::uint32_t passes = route_.count * (2 * kMaxRiseSteps + 1) + 1;
  for (std::uint32_t pass = 0; pass < passes; ++pass) {
    maybe_start_transition(in);
    if (transition_.active && transition_.phase > 0) {
      if (!std::isfinite(transition_.d0_m) && !std::isfinite(cut_applied_z_m_)) {
        hold_here(in.vehicle);  // one cycle: the scan that cuts the crest is the next one
        horizon_.size = 0;
        return Attempt{true, EventReason::kNoSurface};
      }
      if (!std::isfinite(transition_.d0_m)) {
        const ViewStep probe = view_step(surface, in.vehicle, nullptr, rule_toward(target()), params_.view);
        if (probe.status != StepStatus::kOk || !(probe.frame.d_m > params_.view.d_view_m / kTransitionRatio)) {
          transition_.active = false;  // the upper face is near enough for the sweep above to join
          last_transition_z_m_ = transition_.z_m;
          new_target();
          continue;
        }
        transition_.d0_m = probe.frame.d_m;
        const double steps = std::ceil(std::log(params_.view.d_view_m / transition_.d0_m) / std::log(kTransitionRatio));
        // The first sweep holds d0, right above the sweep below: the two differ in height only, as
        // any two sweeps do. Each next one steps in by the ratio, and the sweep above the last one
        // holds d_view.
        const double sweeps = std::max(2.0, 2.0 * std::ceil(steps / 2.0));
        transition_.sweeps = static_cast<std::uint32_t>(std::min(sweeps, 8.0));
        transition_.ratio = std::pow(params_.view.d_view_m / transition_.d0_m, 1.0 / transition_.sweeps);
      }
      transition_view_ = params_.view;
      transition_view_.d_view_m =
          transition_.d0_m * std::pow(transition_.ratio, static_cast<double>(transition_.phase - 1));
    }
    rule = rule_toward(target());
    rule.max_landmark_depth_m = rule.paper ? 0.0 : params_.view.d_view_m;
    first = view_step(surface, in.vehicle, nullptr, rule, active_view());
    out_.surface = first.status;
    if (first.status != StepStatus::kOk) {
      horizon_.size = 0;
      return Attempt{false, EventReason::kNoSurface};
    }
    if (!first.decision.reached) {
      break;
    }
    new_target();
    if (transition_.active) {
      // Each transition sweep is a sweep of its own at the same height, and so is the one after.
      ++transition_.phase;
      force_sweep_event_ = true;
      // sweeps is set at phase 1's first cycle (its distance measured), so 0 means not yet.
      if (transition_.sweeps > 0 && transition_.phase > transition_.sweeps) {
        transition_.active = false;
        last_transition_z_m_ = transition_.z_m;
      }
      continue;
    }
    if (sweep_target_ < sweep_targets_) {
      ++sweep_target_;
      update_leg_view();
      continue;
    }
    ++landmark_;
    if (state_ == MissionState::kTransit) {
      transition(MissionState::kInspect, EventReason::kFirstLandmarkReached, in.t_ns);
    } else {
      emit(EventReason::kLandmarkReached, in.t_ns);
    }
    if (landmark_ >= route_.count) {
      landmark_ = route_.count - 1;
      return_direct_ = false;
      new_target();
      transition(MissionState::kReturn, EventReason::kAllLandmarksReached, in.t_ns);
      return Attempt{true, EventReason::kNoSurface};
    }
    plan_sweeps();
  }
  if (transition_.active && transition_.phase > 0) {
    fly_transition_height(first, rule);
  }
  horizon_.size = 1;
  horizon_.status = StepStatus::kOk;
  extend_horizon(surface, rule, active_view(), horizon_);
  publish_horizon(in.t_ns);
  return Attempt{true, EventReason::kNoSurface};
}

Mission::Attempt Mission::plan_return(const MissionInput& in, const NearestSource& surface) {
  const Eigen::Vector3d& home = start_.p_map_m;
  if ((in.vehicle.p_map_m - home).norm() <= params_.mission.return_tolerance_m) {
    hold_pose_ = in.vehicle;
    transition(MissionState::kDone, EventReason::kReturnComplete, in.t_ns);
    hold_here(hold_pose_);
    return Attempt{true, EventReason::kNoSurface};
  }
  // Never lower than the route's lowest landmark until above the start: the ground under the
  // vehicle is outside the LiDAR's view, so the clearance check cannot see a descent toward it
  // (a return that sank along the face to a start 4 m below the rows then flew home 5 m over the
  // ground, clearance 4.9 m). The start's own column is the one the vehicle climbed through.
  const Eigen::Vector3d above_home(home.x(), home.y(), std::max(home.z(), floor_z_m_));
  if (!return_direct_) {
    const SignRule rule = rule_toward(above_home);
    ViewStep& first = horizon_.steps[0];
    first = view_step(surface, in.vehicle, nullptr, rule, params_.view);
    out_.surface = first.status;
    if (first.status == StepStatus::kOk && !first.decision.reached) {
      horizon_.size = 1;
      horizon_.status = StepStatus::kOk;
      extend_horizon(surface, rule, params_.view, horizon_);
      publish_horizon(in.t_ns);
      return Attempt{true, EventReason::kNoSurface};
    }
    if (first.status == StepStatus::kOk) {
      return_direct_ = true;
      emit(EventReason::kReturnApproach, in.t_ns);
    }
  }
  const Eigen::Vector3d& x = in.vehicle.p_map_m;
  const bool over_home = std::hypot(x.x() - home.x(), x.y() - home.y()) <= params_.mission.return_tolerance_m;
  plan_straight(in.vehicle,
                over_home ? home : Eigen::Vector3d(home.x(), home.y(), std::max({x.z(), home.z(), floor_z_m_})),
                start_.yaw_rad);
  return Attempt{true, EventReason::kNoSurface};
}

Mission::Attempt Mission::plan_active(const MissionInput& in, const NearestSource& surface,
                                      const NearestSource& all_points) {
  Attempt a;
  if (state_ == MissionState::kTransit || state_ == MissionState::kInspect) {
    a = plan_toward_landmark(in, surface);
    if (!a.ok) {
      return a;
    }
  }
  if (state_ == MissionState::kReturn) {
    a = plan_return(in, surface);
  }
  if (state_ == MissionState::kDone) {
    return Attempt{true, EventReason::kNoSurface};
  }
  out_.verdict = check_horizon(out_.accepted(), in.vehicle, all_points, params_.safety);
  if (!out_.verdict.accepted()) {
    return Attempt{false, EventReason::kSafetyVeto};
  }
  out_.has_reference = true;
  out_.reference = out_.references[0];
  return Attempt{true, EventReason::kNoSurface};
}

const MissionOutput& Mission::update(const MissionInput& in, const NearestSource& surface,
                                     const NearestSource& all_points) {
  out_.stale = check_staleness(in.t_ns, in.sensors, params_.safety);
  out_.verdict = SafetyVerdict{};
  out_.surface = StepStatus::kOk;
  if (!finite_pose(in.vehicle)) {
    refuse_pose(in);
    out_.state = state_;
    out_.landmark = landmark_;
    guard_output();
    return out_;
  }
  has_finite_pose_ = true;
  last_finite_pose_ = in.vehicle;
  switch (state_) {
    case MissionState::kIdle:
    case MissionState::kAbort:
      out_.has_reference = false;
      out_.reference_count = 0;
      break;
    case MissionState::kDone:
      hold_here(hold_pose_);
      break;
    case MissionState::kHold: {
      hold_here(hold_pose_);
      const bool timed_out = in.t_ns - hold_since_ns_ >= params_.safety.hold_timeout_ns;
      const bool give_up_now =
          hold_cause_ == EventReason::kNoSurface && params_.mission.on_no_surface == NoSurfaceAction::kReturn;
      if ((timed_out || give_up_now) && resume_state_ == MissionState::kReturn) {
        if (timed_out) {
          transition(MissionState::kAbort, EventReason::kReturnBlocked, in.t_ns);
          out_.has_reference = false;
          out_.reference_count = 0;
          break;
        }
      } else if (timed_out || give_up_now) {
        return_direct_ = false;
        new_target();
        transition(MissionState::kReturn, timed_out ? EventReason::kHoldTimeout : EventReason::kNoSurfaceReturn,
                   in.t_ns);
        const Attempt a = plan_active(in, surface, all_points);
        if (!a.ok) {
          enter_hold(in, a.hold_reason);
        }
        break;
      }
      if (out_.stale != StaleSensor::kNone && resume_state_ != MissionState::kReturn) {
        break;  // still stale: keep holding
      }
      // Probe: would the interrupted state fly now?
      state_ = resume_state_;
      const Attempt a = plan_active(in, surface, all_points);
      if (a.ok) {
        emit(EventReason::kResumed, in.t_ns);
      } else {
        resume_state_ = state_;  // the probe may have advanced (e.g. INSPECT -> RETURN)
        hold_cause_ = a.hold_reason;
        state_ = MissionState::kHold;
        hold_here(hold_pose_);
      }
      break;
    }
    case MissionState::kTransit:
    case MissionState::kInspect:
    case MissionState::kReturn: {
      if (out_.stale != StaleSensor::kNone && state_ != MissionState::kReturn) {
        enter_hold(in, EventReason::kStaleSensor);
        break;
      }
      const Attempt a = plan_active(in, surface, all_points);
      if (!a.ok) {
        enter_hold(in, a.hold_reason);
      }
      break;
    }
  }
  out_.state = state_;
  out_.landmark = landmark_;
  guard_output();
  return out_;
}

}  // namespace saflip::core
