#pragma once
// What a photogrammetry tool needs from a simulated inspection (issue "does the inspection
// reconstruct?"), written beside the mission's report:
//
//   images/capture_NNNN.png     the camera's image at every capture (renderer.hpp)
//   colmap/cameras.txt          COLMAP's text model: the camera, and
//   colmap/images.txt           every capture's pose (world-to-camera, map frame, metres),
//   colmap/points3D.txt         empty (COLMAP triangulates)
//   captures_images.csv         the same poses as a plain table
//   truth/roi_points.ply        the true surface of the region of interest, as points with normals
//   truth/mesh.ply              the world's true mesh (what cloud-to-mesh distances are measured to)
//
// Host code: allocates; renders on the pool; one caller thread.

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "saflip/core/pose.hpp"
#include "saflip/sim/render/intrinsics.hpp"
#include "saflip/sim/render/renderer.hpp"
#include "saflip/sim/scoring/ground_truth.hpp"

namespace saflip::sim {

struct CaptureView {
  std::int64_t t_ns = 0;
  core::ViewPose pose{};  // true vehicle pose when the image was taken
  int sweep = -1;
  Eigen::Vector3d v_map_m_s = Eigen::Vector3d::Zero();  // true velocity then (motion blur)
  double yaw_rate_rad_s = 0.0;
};

struct CaptureSetOptions {
  Intrinsics camera{};
  double camera_yaw_in_body_rad = 0.0;
  RenderOptions render{};
  double exposure_s = 0.0;  // > 0 with render.blur_steps > 1: motion blur over the exposure
  std::int64_t t0_ns = 0;   // mission start, for the CSV's times
  /// Called after each image with (done, total).
  std::function<void(std::size_t, std::size_t)> progress;
};

/// The image file name of capture i (0-based): capture_0001.png for i = 0.
std::string capture_image_name(std::size_t i);

/// The COLMAP world-to-camera rotation (qw, qx, qy, qz) and translation of a camera pose.
void colmap_pose(const CameraPose& pose, Eigen::Quaterniond& q_cw, Eigen::Vector3d& t_cw);

/// Writes everything above under `out_dir`. False with a message naming the file on failure.
bool write_capture_set(const std::string& out_dir, const World& world, std::span<const CaptureView> views,
                       std::span<const SurfaceSample> roi, const CaptureSetOptions& options, WorkerPool& pool,
                       std::string& error);

/// Binary little-endian PLY of a triangle mesh (vertices as float, faces as uint32 lists).
bool write_mesh_ply(const std::string& path, const TriangleMesh& mesh, std::string& error);
/// Binary little-endian PLY of points (float xyz), with optional normals and a float scalar per
/// point (named `scalar_name`), for the clouds reconstruct writes.
bool write_points_ply(const std::string& path, std::span<const Eigen::Vector3d> points,
                      std::span<const Eigen::Vector3d> normals, std::span<const double> scalar,
                      const std::string& scalar_name, std::string& error);

}  // namespace saflip::sim
