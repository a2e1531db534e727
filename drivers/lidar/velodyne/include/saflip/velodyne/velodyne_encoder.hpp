#pragma once
// Encode direction for the simulator's VLP-16: ranges per ring and column in, byte-exact data
// packets out. The inverse of decode_packet + ScanAssembler to the format's resolution (2 mm,
// 0.01 deg).

#include <cstdint>
#include <span>

#include "saflip/velodyne/velodyne_packet.hpp"

namespace saflip::drivers::velodyne {

struct EncoderConfig {
  Model model = Model::kVlp16;
  ReturnMode mode = ReturnMode::kStrongest;
  double rpm = 600.0;
  std::uint8_t product_id = 0x22;  // what the simulated firmware reports (0x24 for a Hi-Res)
};

/// Columns carried by one packet: 24 single-return, 12 in dual mode.
constexpr std::uint32_t columns_per_packet(ReturnMode m) {
  return m == ReturnMode::kDual ? 12U : 24U;
}

/// Builds one packet. `ranges_m` and `intensity` hold columns_per_packet(mode) columns of 16 rings,
/// column-major (index = column * 16 + ring, ring 0 lowest), the layout a decoded scan has. In dual
/// mode `second_ranges_m` / `second_intensity` give the strongest return (even blocks carry
/// `ranges_m` as the last return); ignored otherwise and may be empty. A range <= 0, non-finite or
/// beyond 131 m (the u16 x 2 mm limit) is written as "no return". Block azimuths follow from
/// `azimuth0_cdeg` (first block) and cfg.rpm. Returns false (out untouched) when a span is too short.
/// No allocation, O(1). Any thread.
bool encode_ranges(const EncoderConfig& cfg, std::uint32_t timestamp_us, double azimuth0_cdeg,
                   std::span<const float> ranges_m, std::span<const std::uint8_t> intensity,
                   std::span<const float> second_ranges_m, std::span<const std::uint8_t> second_intensity,
                   std::span<std::uint8_t, kPacketBytes> out);

/// Azimuth advance per packet in 0.01 deg at cfg.rpm; the simulator adds it to azimuth0_cdeg and
/// packet_period_us() to the timestamp for the next packet.
double azimuth_step_per_packet_cdeg(const EncoderConfig& cfg);
/// Time between packets in us (1327.104 single-return, 663.552 dual).
double packet_period_us(ReturnMode m);

}  // namespace saflip::drivers::velodyne
