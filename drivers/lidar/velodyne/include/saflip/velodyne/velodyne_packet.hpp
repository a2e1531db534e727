#pragma once
// Velodyne VLP-16 / Puck LITE / Puck Hi-Res data packet: byte layout, model tables, and the pure
// codec in both directions (../shared/notes/lidar-formats.md section 1).
//
// 1206-byte UDP payload (port 2368), little-endian: 12 blocks of 100 bytes (u16 flag 0xEEFF,
// u16 azimuth in 0.01 deg, 32 x {u16 distance in 2 mm, u8 reflectivity}), u32 timestamp in us past
// the top of the hour at byte 1200, return mode at 1204 (0x37 strongest, 0x38 last, 0x39 dual),
// product id at 1205. Channels 0..15 of a block are firing sequence 1, 16..31 sequence 2;
// laser id = channel % 16.
//
// The model comes from configuration, never from byte 1205 alone: early VLP-16 firmware reports
// 0x21 (the HDL-32E's id), so each model lists the product ids it accepts.

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "saflip/hal/lidar.hpp"

namespace saflip::drivers::velodyne {

inline constexpr std::size_t kPacketBytes = 1206;
inline constexpr std::size_t kBlocks = 12;
inline constexpr std::size_t kChannelsPerBlock = 32;
inline constexpr std::size_t kLasers = 16;
inline constexpr std::uint16_t kBlockFlag = 0xEEFF;
inline constexpr std::uint16_t kAzimuthUnitsPerRev = 36000;
inline constexpr float kDistanceUnitM = 0.002F;
inline constexpr std::uint32_t kMicrosPerHour = 3'600'000'000U;
// Timing (ros-drivers rawdata.h): per laser, per firing sequence, per block; exact in ns.
inline constexpr std::uint32_t kLaserSpacingNs = 2'304;
inline constexpr std::uint32_t kFiringSpacingNs = 55'296;
inline constexpr std::uint32_t kBlockDurationNs = 110'592;
inline constexpr std::uint16_t kDataPort = 2368;
inline constexpr std::uint16_t kPositionPort = 8308;

enum class Model : std::uint8_t { kVlp16, kPuckLite, kVlp16HiRes };
enum class ReturnMode : std::uint8_t { kStrongest = 0x37, kLast = 0x38, kDual = 0x39 };

struct ModelInfo {
  std::string_view name;                    // as on the command line: vlp16, puck-lite, vlp16-hires
  std::array<float, kLasers> vertical_deg;  // by laser id (params/VLP16db.yaml, VLP16_hires_db.yaml)
  std::array<std::uint8_t, 2> product_ids;  // accepted values of byte 1205
};

/// Static table of a model. No allocation, O(1).
const ModelInfo& model_info(Model m);
/// Parses a model name (vlp16, puck-lite, vlp16-hires). Returns false when unknown. O(1).
bool parse_model(std::string_view name, Model& out);
std::string_view to_string(ReturnMode m);

/// Ring (0 = lowest elevation) of each laser id, from the model's vertical angles. O(1).
const std::array<std::uint8_t, kLasers>& ring_of_laser(Model m);
/// Laser id of each ring; inverse of ring_of_laser. O(1).
const std::array<std::uint8_t, kLasers>& laser_of_ring(Model m);

/// One data block as on the wire.
struct Block {
  std::uint16_t azimuth_cdeg = 0;  // 0..35999 (36000, seen in real captures, is folded to 0)
  std::array<std::uint16_t, kChannelsPerBlock> distance_2mm{};  // 0 = no return
  std::array<std::uint8_t, kChannelsPerBlock> reflectivity{};
};

/// A data packet's fields, decoded but not yet turned into points.
struct Packet {
  std::array<Block, kBlocks> blocks{};
  std::uint32_t timestamp_us = 0;  // past the top of the hour, < 3.6e9
  ReturnMode mode = ReturnMode::kStrongest;
  std::uint8_t product_id = 0x22;
};

/// Checks and decodes one payload against the configured model. On failure returns false and sets
/// `why` (kWrongSize, kBadMarker, kBadField, kBadReturnMode, kWrongModel); `out` is then
/// unspecified. Never reads past payload.size(). No allocation, O(1) (1206 bytes). Any thread.
bool decode_packet(std::span<const std::uint8_t> payload, Model model, Packet& out, hal::LidarDrop& why);

/// Writes the exact wire bytes of `in`. Azimuths >= 36000 are written modulo 36000.
/// No allocation, O(1). Any thread.
void encode_packet(const Packet& in, std::span<std::uint8_t, kPacketBytes> out);

/// Time of laser `laser` of firing sequence `seq` (0/1) in block `block` after the packet's
/// timestamp, in ns. In dual mode the two blocks of a pair fired together: pass the pair index.
constexpr std::uint32_t firing_offset_ns(std::uint32_t block, std::uint32_t seq, std::uint32_t laser) {
  return kBlockDurationNs * block + kFiringSpacingNs * seq + kLaserSpacingNs * laser;
}

/// Packets per second at the sensor's fixed firing rate: 1 / (12 blocks x 110.592 us) = 753.5
/// single-return, twice that in dual mode.
constexpr double packets_per_second(ReturnMode m) {
  return (m == ReturnMode::kDual ? 2.0 : 1.0) * 1e9 / (kBlocks * static_cast<double>(kBlockDurationNs));
}

}  // namespace saflip::drivers::velodyne
