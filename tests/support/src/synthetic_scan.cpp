#include "saflip/test/synthetic_scan.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace saflip::test {
namespace {

float bump(float u, float v, float amplitude) {
  return amplitude * (std::sin(0.9F * u) * std::cos(1.3F * v) + 0.5F * std::sin(2.7F * u + 0.4F * v));
}

}  // namespace

std::vector<Eigen::Vector3f> make_lidar_scan(const SyntheticScanConfig& cfg) {
  std::mt19937 rng(cfg.seed);
  std::normal_distribution<float> noise(0.0F, cfg.range_noise_m);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float deg = std::numbers::pi_v<float> / 180.0F;
  std::vector<Eigen::Vector3f> pts;
  pts.reserve(std::size_t{cfg.rings} * cfg.columns);
  for (std::uint32_t c = 0; c < cfg.columns; ++c) {
    const float az = 2.0F * std::numbers::pi_v<float> * static_cast<float>(c) / static_cast<float>(cfg.columns);
    for (std::uint32_t r = 0; r < cfg.rings; ++r) {
      const float t = cfg.rings == 1 ? 0.5F : static_cast<float>(r) / static_cast<float>(cfg.rings - 1);
      const float el = (t - 0.5F) * cfg.vertical_fov_deg * deg;
      const Eigen::Vector3f dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      float range = std::numeric_limits<float>::infinity();
      // Wall x = wall_x_m (only rays heading toward +x).
      if (dir.x() > 1e-3F) {
        const float s = (cfg.wall_x_m - cfg.sensor_m.x()) / dir.x();
        const Eigen::Vector3f hit = cfg.sensor_m + s * dir;
        range = std::min(range, s - bump(hit.y(), hit.z(), cfg.bump_amplitude_m) / dir.x());
      }
      // Ground z = ground_z + slope * x: solve sensor.z + s dz = g + slope (sensor.x + s dx).
      const float denom = dir.z() - cfg.ground_slope * dir.x();
      if (denom < -1e-3F) {
        const float s = (cfg.ground_z_m + cfg.ground_slope * cfg.sensor_m.x() - cfg.sensor_m.z()) / denom;
        if (s > 0.0F) {
          const Eigen::Vector3f hit = cfg.sensor_m + s * dir;
          range = std::min(range, s + bump(hit.x(), hit.y(), cfg.bump_amplitude_m) / -denom);
        }
      }
      if (range > cfg.shell_radius_m) {
        range = std::numeric_limits<float>::infinity();  // grazing hits beyond the shell
      }
      if (!std::isfinite(range)) {
        // Far shell, except the open sky above 10 degrees, which returns nothing.
        range = el > 10.0F * deg ? nan : cfg.shell_radius_m;
      }
      if (std::isnan(range) || range <= 0.0F) {
        pts.emplace_back(nan, nan, nan);
        continue;
      }
      pts.emplace_back(cfg.sensor_m + (range + noise(rng)) * dir);
    }
  }
  return pts;
}

std::vector<Eigen::Vector3f> make_queries(const SyntheticScanConfig& cfg, std::uint32_t count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> stand_off(1.9F, 3.7F);
  std::uniform_real_distribution<float> jitter(-0.5F, 0.5F);
  std::vector<Eigen::Vector3f> q;
  q.reserve(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    const float s = count > 1 ? static_cast<float>(i) / static_cast<float>(count - 1) : 0.5F;
    q.emplace_back(cfg.wall_x_m - stand_off(rng), cfg.sensor_m.y() - 6.0F + 12.0F * s, cfg.sensor_m.z() + jitter(rng));
  }
  return q;
}

SyntheticScanConfig layout_for_points(std::uint32_t points) {
  SyntheticScanConfig cfg;
  switch (points) {
    case 28'800:  // VLP-16 at 10 Hz
      cfg.rings = 16;
      cfg.columns = 1800;
      cfg.vertical_fov_deg = 30.0F;
      break;
    case 65'536:  // OS1-64 at 1024 columns
      cfg.rings = 64;
      cfg.columns = 1024;
      break;
    case 131'072:  // OS1-128 at 1024 columns
      cfg.rings = 128;
      cfg.columns = 1024;
      break;
    case 262'144:  // OS1-128 at 2048 columns
      cfg.rings = 128;
      cfg.columns = 2048;
      break;
    default:  // something organised of about that size
      cfg.rings = 64;
      cfg.columns = points / 64 == 0 ? 1 : points / 64;
      break;
  }
  return cfg;
}

}  // namespace saflip::test
