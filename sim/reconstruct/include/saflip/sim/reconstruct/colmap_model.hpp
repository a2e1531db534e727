#pragma once
// COLMAP's text model (cameras.txt, images.txt, points3D.txt), read back after a reconstruction,
// and the image ids COLMAP's database gave each image (a known-pose triangulation must use them).
//
// Host code: allocates; one thread.

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace saflip::sim {

struct ColmapImage {
  std::uint32_t id = 0;
  std::uint32_t camera_id = 0;
  std::string name;
  Eigen::Quaterniond q_cw = Eigen::Quaterniond::Identity();  // world to camera
  Eigen::Vector3d t_cw = Eigen::Vector3d::Zero();
  [[nodiscard]] Eigen::Vector3d centre() const { return -(q_cw.conjugate() * t_cw); }
};

struct ColmapPoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double error_px = 0.0;
  std::size_t track_length = 0;
};

struct ColmapModel {
  std::vector<std::string> camera_lines;  // as written, "ID MODEL W H params..."
  std::vector<ColmapImage> images;
  std::vector<ColmapPoint> points;
};

/// Reads `dir`/{cameras,images,points3D}.txt. False with a message naming the file.
bool read_colmap_model(const std::string& dir, ColmapModel& out, std::string& error);

/// image name -> image id from COLMAP's SQLite database. False with a message naming the file.
bool read_database_image_ids(const std::string& database_path, std::map<std::string, std::uint32_t>& ids,
                             std::string& error);

}  // namespace saflip::sim
