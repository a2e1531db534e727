#pragma once
// A VLP-16 seeing a flat vertical wall x = wall_x_m in map (ENU) from a given pose, for saflip-fw's
// tests: byte-exact data packets through the simulator's encoder (drivers/velodyne), one per call,
// the azimuth and timestamp advancing as the sensor's do at 600 rpm. No allocation per packet.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>

#include "saflip/velodyne/velodyne_encoder.hpp"

namespace saflip::test {

class WallVlp16 {
 public:
  explicit WallVlp16(double wall_x_m) : wall_x_m_(wall_x_m) {
    ring_deg_ = drivers::velodyne::model_info(drivers::velodyne::Model::kVlp16).vertical_deg;
    std::sort(ring_deg_.begin(), ring_deg_.end());  // rings by elevation, lowest first
  }
  [[nodiscard]] double packet_period_us() const { return drivers::velodyne::packet_period_us(enc_.mode); }

  /// The next packet as seen from (x, y) with yaw (map, ENU; the sensor at base_link).
  std::span<const std::uint8_t> next(double x_m, double yaw_rad) {
    namespace vel = drivers::velodyne;
    const double step_cdeg = vel::azimuth_step_per_packet_cdeg(enc_);
    for (std::uint32_t c = 0; c < kColumns; ++c) {
      const double az = (azimuth_cdeg_ + step_cdeg * c / kColumns) * 0.01 * std::numbers::pi / 180.0;
      for (std::size_t r = 0; r < vel::kLasers; ++r) {
        const double w = ring_deg_[r] * std::numbers::pi / 180.0;
        // REP-103: x toward azimuth 0, the azimuth clockwise seen from above.
        const double dx = std::cos(w) * std::cos(az);
        const double dy = -std::cos(w) * std::sin(az);
        const double mx = std::cos(yaw_rad) * dx - std::sin(yaw_rad) * dy;  // direction in map, x part
        const double range = mx > 1e-6 ? (wall_x_m_ - x_m) / mx : 0.0;
        ranges_[c * vel::kLasers + r] = range > 0.5 && range < 120.0 ? static_cast<float>(range) : 0.0F;
        intensity_[c * vel::kLasers + r] = 100;
      }
    }
    vel::encode_ranges(enc_, static_cast<std::uint32_t>(t_us_), azimuth_cdeg_, ranges_, intensity_, {}, {}, packet_);
    azimuth_cdeg_ = std::fmod(azimuth_cdeg_ + step_cdeg, 36000.0);
    t_us_ = std::fmod(t_us_ + packet_period_us(), 3.6e9);
    return packet_;
  }

 private:
  static constexpr std::uint32_t kColumns = 24;  // single return
  double wall_x_m_;
  drivers::velodyne::EncoderConfig enc_{};
  std::array<float, drivers::velodyne::kLasers> ring_deg_{};
  std::array<float, kColumns * drivers::velodyne::kLasers> ranges_{};
  std::array<std::uint8_t, kColumns * drivers::velodyne::kLasers> intensity_{};
  std::array<std::uint8_t, drivers::velodyne::kPacketBytes> packet_{};
  double azimuth_cdeg_ = 0.0;
  double t_us_ = 1e6;
};

}  // namespace saflip::test
