#pragma once
// LiDAR-like organised scans for tests and benchmarks: a spinning sensor's rays (rings x columns,
// column-major: index = column * rings + ring) cast analytically at a bumpy inclined ground, a
// bumpy wall and a far shell, with range noise and sky no-returns (NaN). Allocates (test-only).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace saflip::test {

struct SyntheticScanConfig {
  std::uint32_t rings = 64;
  std::uint32_t columns = 1024;
  float vertical_fov_deg = 45.0F;  // symmetric about the horizon
  Eigen::Vector3f sensor_m = Eigen::Vector3f::Zero();
  float wall_x_m = 7.0F;     // bumpy vertical wall x = wall_x_m
  float ground_z_m = -2.0F;  // bumpy ground z = ground_z_m + slope * x
  float ground_slope = 0.05F;
  float shell_radius_m = 60.0F;
  float range_noise_m = 0.02F;
  float bump_amplitude_m = 0.3F;
  std::uint32_t seed = 1;
};

/// rings * columns points; sky rays above 10 deg that miss the wall are NaN.
std::vector<Eigen::Vector3f> make_lidar_scan(const SyntheticScanConfig& cfg);

/// `count` query points on a UAV-like path between the sensor and the wall (1.9 .. 3.7 m from it).
std::vector<Eigen::Vector3f> make_queries(const SyntheticScanConfig& cfg, std::uint32_t count, std::uint32_t seed);

/// Typical sensor layouts used by the benchmark: 28,800 (VLP-16), 65,536, 131,072, 262,144 points.
SyntheticScanConfig layout_for_points(std::uint32_t points);

}  // namespace saflip::test
