#pragma once
// Planner-parameter and mission files (DESIGN 8). YAML, `version: 1`, the paper's defaults for
// every key left out. Validated on load: an unknown key, a wrong type, a missing required key or a
// value out of range stops the load with one message naming the file, the key and what was
// expected. Loaders never throw and never abort; they return false and fill `error`.
//
//   version: 1                       # required
//   planner:                         # DESIGN 4.1-4.2
//     d_view_m: 20                   # > safety.clearance_min_m
//     hfov_deg: 69.4                 # alpha, (0, 180)
//     vfov_deg: 45                   # beta, (0, 180)
//     gamma_h: 0.8                   # (0, 1)
//     gamma_v: 0.8                   # (0, 1)
//     horizon: 5                     # N, 1..64
//     camera_yaw_deg: 0              # psi_cam, [-180, 180]
//   filter:                          # DESIGN 4.3
//     mode: cone                     # none | cone
//     margin_deg: 5                  # [0, 45]; alpha/2 and beta/2 + margin < 90
//     range_min_m: 0.5               # >= 0
//     range_max_m: 100               # > range_min_m
//     ground_band_m: 0               # >= 0; points lower than vehicle z - band are not surface; 0 = off
//     deskew: true                   # true | false; move each scan's points to one time with the IMU
//                                    # rate and the pose velocity (core/scan_deskew.hpp); needs an IMU
//   mission:                         # DESIGN 4.4
//     locality_radius_m: 0           # >= 0; 0 = half a horizontal step
//     return_tolerance_m: 0.5        # > 0
//     on_no_surface: hold_then_resume  # hold_then_resume | return
//   safety:                          # DESIGN 4.5
//     clearance_min_m: 5             # > 0
//     step_max_m: 15                 # > 0
//     lidar_max_age_s: 0.5           # > 0
//     imu_max_age_s: 0.1             # > 0
//     pose_max_age_s: 0.1            # > 0
//     hold_timeout_s: 10             # > 0
//   geofence:                        # optional
//     polygon: [[x, y], ...]         # 3..32 vertices in map, metres (optional)
//     z_min_m: -1000                 # < z_max_m
//     z_max_m: 1000
//   waypoints: [[x, y, z], ...]      # mission files: required, 1..256 in map, metres; or a route
//                                    # drawn in QGroundControl (qgc_plan.hpp), mapped to map:
//   waypoints:
//     qgc_plan: route.plan           # relative to this file's folder
//     origin: {lat_deg: 67.0735, lon_deg: 20.955, alt_amsl_m: 385}  # map's (0,0,0): the autopilot's
//                                    # EKF origin; a QGC relative altitude is above alt_amsl_m
//
// Host and start-up code only (allocates, uses yaml-cpp). Thread-safe (no shared state).

#include <span>
#include <string>

#include "saflip/config/yaml_reader.hpp"

#include "saflip/core/mission.hpp"
#include "saflip/core/planner_params.hpp"

namespace saflip::config {

inline constexpr int kFileVersion = 1;

struct MissionFile {
  core::PlannerParams params{};
  core::MissionRoute route{};
};

/// A parameter file: every section optional, `waypoints` allowed (a mission file serves as a
/// parameter file) but not required.
bool load_planner_params(const std::string& path, core::PlannerParams& out, std::string& error);
/// A mission file: as above, and `waypoints` required.
bool load_mission(const std::string& path, MissionFile& out, std::string& error);

/// The same from YAML text; `name` stands for the file in messages (tests, embedded defaults), and
/// its folder is where a QGC plan's relative path starts.
bool parse_planner_params(const std::string& yaml_text, const std::string& name, core::PlannerParams& out,
                          std::string& error);
bool parse_mission(const std::string& yaml_text, const std::string& name, MissionFile& out, std::string& error);

/// For loaders of documents that embed a mission (the simulator's mission files): reads the
/// sections above from an already parsed `root` whose top level may also hold `extra_keys`, which
/// the caller reads itself. Waypoints required; a QGC plan's path is relative to `base_dir` (the
/// document's folder; "" for the working directory). Errors go to `reader`. May throw yaml-cpp
/// exceptions on malformed nodes: call inside the caller's try block.
bool read_mission_document(detail::Reader& reader, const YAML::Node& root, std::span<const char* const> extra_keys,
                           const std::string& base_dir, MissionFile& out);

/// Reads a whole file into `text`; false with "PATH: cannot open/read the file" in `error`.
bool read_file_text(const std::string& path, std::string& text, std::string& error);

}  // namespace saflip::config
