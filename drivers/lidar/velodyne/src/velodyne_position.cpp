#include "saflip/velodyne/velodyne_position.hpp"

#include <algorithm>

#include "saflip/lidar/bytes.hpp"
#include "saflip/velodyne/velodyne_packet.hpp"

namespace saflip::drivers::velodyne {

bool decode_position_packet(std::span<const std::uint8_t> payload, PositionPacket& out, hal::LidarDrop& why) {
  if (payload.size() != kPositionPacketBytes) {
    why = hal::LidarDrop::kWrongSize;
    return false;
  }
  const std::uint8_t* p = payload.data();
  out.timestamp_us = lidar::le32(p + 0xC6);
  if (out.timestamp_us >= kMicrosPerHour || p[0xCA] > 3) {
    why = hal::LidarDrop::kBadField;
    return false;
  }
  out.pps = static_cast<PpsStatus>(p[0xCA]);
  std::size_t n = 0;
  while (n < kNmeaMaxBytes && p[kNmeaOffset + n] != 0) {
    const std::uint8_t ch = p[kNmeaOffset + n];
    if (ch < 0x20 && ch != '\r' && ch != '\n') {
      why = hal::LidarDrop::kBadField;
      return false;
    }
    if (ch > 0x7E) {
      why = hal::LidarDrop::kBadField;
      return false;
    }
    out.nmea[n] = static_cast<char>(ch);
    ++n;
  }
  if (n > 0 && out.nmea[0] != '$') {
    why = hal::LidarDrop::kBadField;
    return false;
  }
  out.nmea_length = static_cast<std::uint8_t>(n);
  return true;
}

void encode_position_packet(const PositionPacket& in, std::span<std::uint8_t, kPositionPacketBytes> out) {
  std::fill(out.begin(), out.end(), std::uint8_t{0});
  std::uint8_t* p = out.data();
  lidar::put_le32(p + 0xC6, in.timestamp_us % kMicrosPerHour);
  p[0xCA] = static_cast<std::uint8_t>(in.pps);
  const std::size_t n = std::min<std::size_t>(in.nmea_length, kNmeaMaxBytes);
  for (std::size_t i = 0; i < n; ++i) {
    p[kNmeaOffset + i] = static_cast<std::uint8_t>(in.nmea[i]);
  }
}

}  // namespace saflip::drivers::velodyne
