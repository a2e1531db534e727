#pragma once
// Simulator mission files (DESIGN 8): a planner mission file (planner_config.hpp: version,
// planner, filter, mission, safety, geofence, waypoints) plus the simulator's own sections:
//
//   name: demo_pit                  # output folder out/<name>/; letters, digits, '-', '_'
//   world:
//     kind: pit_wall                # pit_wall | plane_wall | building | mesh
//     pit_wall: {bench_height_m: 12, face_angle_deg: 70, berm_width_m: 8, benches: 3,
//                length_m: 240, floor_width_m: 60, crest_width_m: 20, curvature_per_m: 0,
//                roughness_m: 0.3, roughness_wavelength_m: 6, resolution_m: 2, seed: 1}
//     recession: {max_m: 8, centre_s_m: 0, half_width_m: 100, vertical_taper: 0.25}  # pit_wall only
//     plane_wall: {width_m: 160, height_m: 40, ground_depth_m: 80, gap_width_m: 0,
//                  gap_centre_x_m: 0, resolution_m: 10}
//     building: {x_min_m: 0, x_max_m: 40, y_min_m: 0, y_max_m: 40, height_m: 30,
//                ground_margin_m: 80, resolution_m: 10}
//     mesh: {path: site.obj, scale: 1, y_up: false}    # OBJ, PLY or STL; path relative to the file
//   lidar: {model: vlp16, rpm: 600, mount_m: [0, 0, 0.15], mount_rpy_deg: [0, 0, 0],
//           range_noise_m: 0.01, max_range_m: 100}
//   vehicle:
//     start: [x, y, z, yaw_deg]     # required: where the mission starts and returns to
//     speed_max_mps: 4, vertical_speed_max_mps: 2, accel_max_mps2: 2, yaw_rate_max_deg_s: 45
//     wind_mean_mps: [0, 0, 0], gust_std_mps: 0, seed: 1
//     position_noise_m: 0.03, bias_std_m: 0.05, yaw_noise_deg: 0.3
//   sim: {max_duration_s: 1800, cycle_hz: 50, imu_rate_hz: 200, seed: 1}
//   roi: {polygon: [[x, y], ...], z_min_m: 0, z_max_m: 40, kinds: [face]}   # coverage region
//
// Every key is checked like the planner's: unknown, wrong type, missing or out of range -> one
// message naming the file, the line, the key and what was expected.
// Host code: allocates; any thread.

#include <optional>
#include <string>
#include <vector>

#include "saflip/config/planner_config.hpp"
#include "saflip/sim/render/intrinsics.hpp"
#include "saflip/sim/scoring/ground_truth.hpp"
#include "saflip/sim/vehicle/multirotor.hpp"
#include "saflip/sim/world/mesh_io.hpp"
#include "saflip/sim/world/scenes.hpp"
#include "saflip/velodyne/velodyne_encoder.hpp"

namespace saflip::sim {

enum class WorldKind : std::uint8_t { kPitWall, kPlaneWall, kBuilding, kMesh };

struct WorldSpec {
  WorldKind kind = WorldKind::kPitWall;
  PitWallParams pit_wall{};
  std::optional<Recession> recession;
  PlaneWallParams plane_wall{};
  BuildingParams building{};
  std::string mesh_path;  // resolved against the mission file's folder
  MeshLoadOptions mesh_options{};
};

struct LidarSpec {
  /// T_base_sensor from the mount position and orientation.
  [[nodiscard]] core::Transform T_base_sensor() const;
  drivers::velodyne::Model model = drivers::velodyne::Model::kVlp16;
  double rpm = 600.0;
  Eigen::Vector3d mount_m = Eigen::Vector3d(0.0, 0.0, 0.15);
  // Mount orientation in base_link: roll, pitch (positive = spin axis tilted forward, the beams
  // look further down in front), yaw. A VLP-16 sees only +-15 deg; tilting it covers the part of
  // the face the camera's 45 deg sees below the horizon.
  Eigen::Vector3d mount_rpy_rad = Eigen::Vector3d::Zero();
  double range_noise_m = 0.01;
  double max_range_m = 100.0;
};

struct SimSettings {
  double max_duration_s = 1800.0;
  double cycle_hz = 50.0;
  double imu_rate_hz = 200.0;
  std::uint64_t seed = 1;
  // The camera's images at every capture (sim/render), for `saflip sim reconstruct`.
  bool images = false;
  int image_width = 1280;
  int image_height = 960;
  double image_noise = 1.5;  // sensor noise, 8-bit levels
  double exposure_s = 0.0;   // > 0: motion blur over the exposure
  int image_supersample = 2;
  // From `camera: {file: ...}`: the calibrated camera at the file's image size (rendering scales
  // it to image_width x image_height); absent, a distortion-free pinhole spanning the planner's FOV.
  std::optional<Intrinsics> camera;
};

struct SimMission {
  std::string name;
  std::string source;  // the file it came from ("(built-in demo)" for the shipped one)
  config::MissionFile mission{};
  WorldSpec world{};
  LidarSpec lidar{};
  VehicleParams vehicle{};
  core::ViewPose start{};
  SimSettings sim{};
  RegionOfInterest roi{};
};

/// Parses a mission document; `name` stands for the file in messages and `base_dir` resolves a
/// relative mesh path. False with the message in `error`.
bool parse_sim_mission(const std::string& yaml_text, const std::string& name, const std::string& base_dir,
                       SimMission& out, std::string& error);
/// Reads and parses a mission file.
bool load_sim_mission(const std::string& path, SimMission& out, std::string& error);

/// The demo mission shipped with saflip (a receded pit wall, two rows of landmarks).
const std::string& demo_mission_yaml();

}  // namespace saflip::sim
