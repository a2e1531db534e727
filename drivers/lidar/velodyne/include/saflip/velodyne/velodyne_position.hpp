#pragma once
// Velodyne position packet (UDP port 8308, 512 bytes): timestamp at 0xC6 (u32 us past the hour),
// PPS status at 0xCA (0 absent, 1 synchronising, 2 locked, 3 error), NMEA sentence from 0xCE
// (up to 128 bytes, NUL-terminated; $GPRMC or $GPGGA). ../shared/notes/lidar-formats.md.

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "saflip/hal/lidar.hpp"

namespace saflip::drivers::velodyne {

inline constexpr std::size_t kPositionPacketBytes = 512;
inline constexpr std::size_t kNmeaOffset = 0xCE;
inline constexpr std::size_t kNmeaMaxBytes = 128;

enum class PpsStatus : std::uint8_t { kAbsent = 0, kSynchronizing = 1, kLocked = 2, kError = 3 };

struct PositionPacket {
  std::uint32_t timestamp_us = 0;
  PpsStatus pps = PpsStatus::kAbsent;
  std::array<char, kNmeaMaxBytes> nmea{};  // not NUL-terminated when exactly 128 bytes
  std::uint8_t nmea_length = 0;            // 0 when the sensor has no GPS sentence

  [[nodiscard]] std::string_view nmea_sentence() const { return {nmea.data(), nmea_length}; }
};

/// Checks and decodes a position packet: size 512 (kWrongSize), timestamp < 1 h and PPS <= 3
/// (kBadField), NMEA empty or starting with '$' and printable up to its NUL (kBadField).
/// No allocation, O(1). Any thread.
bool decode_position_packet(std::span<const std::uint8_t> payload, PositionPacket& out, hal::LidarDrop& why);

/// Writes a 512-byte position packet (all other bytes zero). No allocation, O(1).
void encode_position_packet(const PositionPacket& in, std::span<std::uint8_t, kPositionPacketBytes> out);

}  // namespace saflip::drivers::velodyne
