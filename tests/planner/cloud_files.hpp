#pragma once
// Writes small point-cloud files for the reader and `saflip plan` tests: PLY ascii / binary (little
// or big endian) and PCD ascii / binary, with an extra field before x so offsets matter.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace saflip::test {

/// A fresh directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

void write_bytes(const std::string& path, const std::string& bytes);
std::string ply_ascii(const std::vector<Eigen::Vector3f>& pts);
std::string ply_binary(const std::vector<Eigen::Vector3f>& pts, bool big_endian);
std::string pcd_ascii(const std::vector<Eigen::Vector3f>& pts);
std::string pcd_binary(const std::vector<Eigen::Vector3f>& pts);

/// The wall x = 25 m, y and z in [-10, 10] every 0.5 m.
std::vector<Eigen::Vector3f> wall_25m_points();

}  // namespace saflip::test
