#include "saflip/velodyne/velodyne_encoder.hpp"

#include <cmath>

namespace saflip::drivers::velodyne {
namespace {

std::uint16_t to_2mm(float r_m) {
  if (!(r_m > 0.0F) || !std::isfinite(r_m)) {
    return 0;
  }
  const long d = std::lround(static_cast<double>(r_m) / static_cast<double>(kDistanceUnitM));
  return d <= 0 || d > 0xFFFF ? std::uint16_t{0} : static_cast<std::uint16_t>(d);
}

std::uint16_t wrap_cdeg(double az) {
  double a = std::fmod(std::round(az), static_cast<double>(kAzimuthUnitsPerRev));
  if (a < 0) {
    a += kAzimuthUnitsPerRev;
  }
  return static_cast<std::uint16_t>(a);
}

}  // namespace

double packet_period_us(ReturnMode m) {
  return (m == ReturnMode::kDual ? kBlocks / 2 : kBlocks) * static_cast<double>(kBlockDurationNs) / 1000.0;
}

double azimuth_step_per_packet_cdeg(const EncoderConfig& cfg) {
  return cfg.rpm / 60.0 * kAzimuthUnitsPerRev * packet_period_us(cfg.mode) * 1e-6;
}

bool encode_ranges(const EncoderConfig& cfg, std::uint32_t timestamp_us, double azimuth0_cdeg,
                   std::span<const float> ranges_m, std::span<const std::uint8_t> intensity,
                   std::span<const float> second_ranges_m, std::span<const std::uint8_t> second_intensity,
                   std::span<std::uint8_t, kPacketBytes> out) {
  const bool dual = cfg.mode == ReturnMode::kDual;
  const std::size_t n = static_cast<std::size_t>(columns_per_packet(cfg.mode)) * kLasers;
  if (ranges_m.size() < n || intensity.size() < n ||
      (dual && (second_ranges_m.size() < n || second_intensity.size() < n))) {
    return false;
  }
  const auto& laser = laser_of_ring(cfg.model);
  const double cdeg_per_ns = cfg.rpm / 60.0 * kAzimuthUnitsPerRev * 1e-9;
  Packet pkt;
  pkt.timestamp_us = timestamp_us % kMicrosPerHour;
  pkt.mode = cfg.mode;
  pkt.product_id = cfg.product_id;
  const std::size_t step = dual ? 2 : 1;
  for (std::size_t b = 0; b < kBlocks; b += step) {
    const std::size_t firing_block = b / step;
    const std::uint16_t az =
        wrap_cdeg(azimuth0_cdeg + cdeg_per_ns * static_cast<double>(firing_block * kBlockDurationNs));
    for (std::size_t k = 0; k < step; ++k) {
      Block& blk = pkt.blocks[b + k];
      blk.azimuth_cdeg = az;
      const std::span<const float> r = k == 0 ? ranges_m : second_ranges_m;
      const std::span<const std::uint8_t> in = k == 0 ? intensity : second_intensity;
      for (std::size_t seq = 0; seq < 2; ++seq) {
        const std::size_t column = firing_block * 2 + seq;
        for (std::size_t ring = 0; ring < kLasers; ++ring) {
          const std::size_t ch = seq * kLasers + laser[ring];
          blk.distance_2mm[ch] = to_2mm(r[column * kLasers + ring]);
          blk.reflectivity[ch] = in[column * kLasers + ring];
        }
      }
    }
  }
  encode_packet(pkt, out);
  return true;
}

}  // namespace saflip::drivers::velodyne
