#pragma once
// The inspection camera's image, rendered from the simulator's Embree scene (issue "does the
// inspection reconstruct?"): the world's mesh with the procedural rock texture (rock_texture.hpp),
// a fixed sun with shadows plus ambient light and Lambert shading, the mission's camera model
// (intrinsics.hpp), supersampled, with optional sensor noise and motion blur along the vehicle's
// motion during the exposure.
//
// Host code: render() allocates its per-row ray buffers and the image; it splits rows over the
// simulator's WorkerPool (one thread calls render at a time). Output is independent of the thread
// count (noise is seeded per pixel).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "saflip/core/pose.hpp"
#include "saflip/sim/common/worker_pool.hpp"
#include "saflip/sim/render/intrinsics.hpp"
#include "saflip/sim/render/rock_texture.hpp"
#include "saflip/sim/world/world.hpp"

namespace saflip::sim {

/// Where the camera is: R_map_cam's columns are the camera's x (right), y (down), z (optical
/// axis) in map; C is its centre.
struct CameraPose {
  Eigen::Matrix3d R_map_cam = Eigen::Matrix3d::Identity();
  Eigen::Vector3d C_map_m = Eigen::Vector3d::Zero();

  /// The camera of a vehicle at `body` (roll and pitch zero, DESIGN 4.1) looking along body +x
  /// turned by `yaw_in_body_rad`.
  static CameraPose from_view(const core::ViewPose& body, double yaw_in_body_rad);
};

struct RenderOptions {
  TextureParams texture{};
  Eigen::Vector3d sun_dir_map = Eigen::Vector3d(-0.35, -0.45, 0.82).normalized();  // toward the sun
  double sun = 0.9;      // direct light on a surface facing the sun
  double ambient = 0.3;  // sky light everywhere
  bool shadows = true;
  int supersample = 2;       // samples per pixel along each axis
  double noise_sigma = 1.5;  // sensor noise, 8-bit levels (0: none)
  std::uint64_t noise_seed = 1;
  int blur_steps = 1;  // sub-exposures between the start and end pose (1: no motion blur)
  double max_range_m = 500.0;
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, 3 bytes a pixel
};

/// Renders the image seen by a camera moving from `start` to `end` during the exposure (pass the
/// same pose twice for a still camera). False with `error` when the intrinsics are invalid.
bool render(const World& world, const Intrinsics& camera, const CameraPose& start, const CameraPose& end,
            const RenderOptions& options, WorkerPool& pool, Image& out, std::string& error);

}  // namespace saflip::sim
