#include "cloud_files.hpp"

#include <unistd.h>

#include <atomic>
#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>

namespace saflip::test {
namespace {

template <typename T>
void put(std::string& out, T v, bool big_endian) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian == (std::endian::native == std::endian::little)) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) {
      std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
  }
  out.append(b, sizeof(T));
}

}  // namespace

TempDir::TempDir() {
  static std::atomic<int> n{0};
  path_ = std::filesystem::temp_directory_path() /
          ("saflip_planner_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string ply_ascii(const std::vector<Eigen::Vector3f>& pts) {
  std::ostringstream s;
  s << "ply\nformat ascii 1.0\ncomment written by saflip tests\nelement vertex " << pts.size()
    << "\nproperty uchar intensity\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (const auto& p : pts) {
    s << "7 " << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  return s.str();
}

std::string ply_binary(const std::vector<Eigen::Vector3f>& pts, bool big_endian) {
  std::string out = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex " + std::to_string(pts.size()) +
                    "\nproperty ushort intensity\nproperty double x\nproperty double y\nproperty float z\nend_header\n";
  for (const auto& p : pts) {
    put<std::uint16_t>(out, 7, big_endian);
    put<double>(out, p.x(), big_endian);
    put<double>(out, p.y(), big_endian);
    put<float>(out, p.z(), big_endian);
  }
  return out;
}

std::string pcd_header(std::size_t n, const char* data) {
  return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS intensity x y z\nSIZE 4 4 4 8\n"
         "TYPE U F F F\nCOUNT 1 1 1 1\nWIDTH " +
         std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) + "\nDATA " + data +
         "\n";
}

std::string pcd_ascii(const std::vector<Eigen::Vector3f>& pts) {
  std::ostringstream s;
  s << pcd_header(pts.size(), "ascii");
  for (const auto& p : pts) {
    s << "7 " << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  return s.str();
}

std::string pcd_binary(const std::vector<Eigen::Vector3f>& pts) {
  std::string out = pcd_header(pts.size(), "binary");
  for (const auto& p : pts) {
    put<std::uint32_t>(out, 7, false);
    put<float>(out, p.x(), false);
    put<float>(out, p.y(), false);
    put<double>(out, p.z(), false);
  }
  return out;
}

std::vector<Eigen::Vector3f> wall_25m_points() {
  std::vector<Eigen::Vector3f> pts;
  for (int y = -20; y <= 20; ++y) {
    for (int z = -20; z <= 20; ++z) {
      pts.emplace_back(25.0F, 0.5F * static_cast<float>(y), 0.5F * static_cast<float>(z));
    }
  }
  return pts;
}

}  // namespace saflip::test
