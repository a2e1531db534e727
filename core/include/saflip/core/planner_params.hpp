#pragma once
// Parameters of the planner, the surface-of-interest filter, the mission and safety (DESIGN 4, 8),
// with the paper's defaults. Plain data: files are read and validated outside core
// (rt_loop/config); core re-checks the ranges it relies on with `check()` and refuses to run on
// values that would break an equation (division by zero, an empty cone) rather than trusting.
//
// Units: metres, radians, nanoseconds inside; files use degrees and seconds (DESIGN 3).
// All functions: no allocation, O(1) or O(geofence vertices), pure, any thread.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <numbers>

namespace saflip::core {

inline constexpr double deg_to_rad(double deg) {
  return deg * std::numbers::pi / 180.0;
}
inline constexpr double rad_to_deg(double rad) {
  return rad * 180.0 / std::numbers::pi;
}

/// Longest horizon a planner is sized for; N is validated against it.
inline constexpr std::uint32_t kMaxHorizon = 64;

/// Which step rule the planner runs (DESIGN 4.4).
enum class StepRule : std::uint8_t {
  kSaflip,  // the default: works on every site without per-site keys (README, planner section)
  // The paper's step exactly, for comparison: equations 1-5 with up x nu_x left unnormalised, the
  // landmark signs of DESIGN 4.4 as written (s_h = sign(nu_y.(W - x)) beyond half a horizontal
  // step, then s_v = sign(nu_z.(W - x)) beyond half a vertical step), none of saflip's
  // refinements: no face span, no distance at the reference, no crossing, corner, climb or
  // hysteresis rule. face_span_m, distance_at_ref and hov_at_level_distance are ignored.
  kPaper,
};

/// The view-pose step (DESIGN 4.1, 4.2).
struct ViewParams {
  double d_view_m = 20.0;              // viewing distance to hold
  double hfov_rad = deg_to_rad(69.4);  // alpha
  double vfov_rad = deg_to_rad(45.0);  // beta
  double gamma_h = 0.8;                // horizontal overlap, in (0, 1)
  double gamma_v = 0.8;                // vertical overlap, in (0, 1)
  std::uint32_t horizon = 5;           // N, 1..kMaxHorizon
  double camera_yaw_rad = 0.0;         // psi_cam: camera yaw in base_link (calibration)
  // Width of face whose direction the view yaw and the landmark offsets use (0: the nearest point
  // alone, DESIGN 4.1 step 5 and 4.4 as in the paper). On rough rock the nearest point's
  // direction swings with every bump (+-20 deg on the simulated pit's 0.3 m roughness): the camera
  // swung with it, and a landmark 18 m off the face jumped by metres along it from one step to the
  // next. About the image footprint squares both to the face the image will hold. The default is
  // d_view (the loader keeps it so when a file sets d_view but not the span); 0 = the paper's.
  double face_span_m = 20.0;
  // Move x_ref along nu'_x to d_view from its own nearest point (false: d_insp corrects the
  // distance only at x, DESIGN 4.1 step 4 as in the paper, so x_ref keeps whatever the face does
  // over the step). Where the face steps - a vertical switch past a bench crest onto the face set
  // back behind the berm - the paper's reference missed d_view by 2 m; the next step corrected it.
  bool distance_at_ref = true;
  // Take d_hov at the level distance d / |nu_x,xy| (bounded at a 50 deg face) instead of at d
  // (false: DESIGN 4.1 step 3 as in the paper). The camera looks level, so on a face leaning back
  // its image meets the face farther than d and is that much wider: on a 55 deg face steps of d_hov
  // at d overlapped 0.86 for gamma_H 0.8.
  bool hov_at_level_distance = true;
  // A horizontal step moves the image at most 1.5 steps across, translation and turn together:
  // where the face turns faster (an internal corner) the step is shortened or turns in place
  // (view_step.hpp). False: the turn is whatever the yaw at x_ref says (DESIGN 4.1).
  bool limit_image_shift = true;
  StepRule rule = StepRule::kSaflip;
};

enum class FilterMode : std::uint8_t {
  kNone,  // the paper's raw behaviour: every finite point is surface
  kCone,  // view cone + range + ground band (DESIGN 4.3)
};

/// Surface of interest (DESIGN 4.3).
struct FilterParams {
  FilterMode mode = FilterMode::kCone;
  double margin_rad = deg_to_rad(5.0);  // added to alpha/2 and beta/2
  double range_min_m = 0.5;
  double range_max_m = 100.0;
  // Ground rejection: points lower than (vehicle z - ground_band_m) are not surface. 0 = off.
  // The band starts below the lowest point a vertical face can show inside the default cone at
  // d_view (20 m x tan(27.5 deg) = 10.4 m would cut the face) - so the default is off and
  // missions over a bench floor set it (e.g. 8 m).
  double ground_band_m = 0.0;
  // Floor rejection: points more than floor_min_below_m below the vehicle on a surface that
  // slopes less than floor_slope_max_rad along the scan's column are not surface (0 = off). Faces
  // are 55-80 deg, floors and berms a few degrees: 30 deg leaves room for 0.5 m roughness on both.
  double floor_slope_max_rad = deg_to_rad(30.0);
  double floor_min_below_m = 1.0;
  // The cone reaches this far from the heading on the side the vehicle sweeps toward, for points
  // no more than floor_min_below_m below the vehicle (0 = off: the cone stays symmetric). A face
  // ahead across an internal corner lies square to the one in view, outside the camera's field
  // until the vehicle is nearer to it than d_view: seen up to 90 deg it is the nearest surface
  // exactly where the vehicle must stop and turn (the view step then turns it, view_step.hpp).
  double ahead_rad = deg_to_rad(90.0);
  // Move every point of a scan to one time with the IMU's rate and the pose's velocity before
  // the scan is processed (core/scan_deskew.hpp; done by the flight cycle, not by the planner).
  // On by default: the IMU is there for it; off gives the raw sweep (a vehicle without an IMU
  // for saflip, `imu: none`, is never deskewed).
  bool deskew = true;
};

/// What the mission does when no point of the surface of interest is left (DESIGN 4.3, 4.4).
enum class NoSurfaceAction : std::uint8_t {
  kHoldThenResume,  // HOLD; resume when a surface is seen again; RETURN after hold_timeout
  kReturn,          // HOLD for one cycle (the event is logged), then RETURN
};

struct MissionParams {
  double locality_radius_m = 0.0;   // landmark reached within this; 0 = half a step (d_hov/2, d_vov/2)
  double return_tolerance_m = 0.5;  // RETURN is done within this of the start position
  NoSurfaceAction on_no_surface = NoSurfaceAction::kHoldThenResume;
};

/// Geofence: a polygon in x-y (map) and a z band. No vertices = no horizontal fence.
struct Geofence {
  static constexpr std::uint32_t kMaxVertices = 32;
  std::array<Eigen::Vector2d, kMaxVertices> vertices_map_m{};
  std::uint32_t vertex_count = 0;
  double z_min_m = -1.0e9;
  double z_max_m = 1.0e9;

  /// True when p lies inside the polygon (even-odd rule; edges count as inside) and the z band.
  /// O(vertices).
  [[nodiscard]] bool contains(const Eigen::Vector3d& p_map_m) const;
};

struct SafetyParams {
  double clearance_min_m = 5.0;
  double step_max_m = 15.0;
  std::int64_t lidar_max_age_ns = 500'000'000;  // 0.5 s: a few scans at 10-20 Hz
  std::int64_t imu_max_age_ns = 100'000'000;
  std::int64_t pose_max_age_ns = 100'000'000;
  std::int64_t hold_timeout_ns = 10'000'000'000;
  Geofence geofence{};
};

struct PlannerParams {
  ViewParams view{};
  FilterParams filter{};
  MissionParams mission{};
  SafetyParams safety{};
};

/// First parameter core cannot run with, or kOk. Loaders give people the full message; core only
/// needs to refuse.
enum class ParamsCheck : std::uint8_t {
  kOk,
  kBadViewDistance,  // d_view must be > clearance_min and finite
  kBadFov,           // alpha, beta in (0, pi)
  kBadOverlap,       // gamma in (0, 1)
  kBadHorizon,       // 1..kMaxHorizon
  kBadFilter,        // margin >= 0, cone half-angles < pi/2, 0 <= range_min < range_max, band >= 0
  kBadMission,       // locality >= 0, return tolerance > 0
  kBadSafety,        // clearance > 0, step_max > 0, ages and timeout > 0, z_min < z_max
};
[[nodiscard]] ParamsCheck check(const PlannerParams& p);
[[nodiscard]] const char* to_string(ParamsCheck c);

}  // namespace saflip::core
