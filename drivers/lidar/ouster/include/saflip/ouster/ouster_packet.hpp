#pragma once
// Ouster OS0/OS1/OS2 lidar packets: sensor intrinsics, packet formats and field access
// (../shared/notes/lidar-formats.md section 2).
//
// LEGACY (firmware 2.x): no packet header; columns_per_packet columns of
//   u64 timestamp ns | u16 measurement_id | u16 frame_id | u32 encoder count | N x 12-byte pixels |
//   u32 status (0xFFFFFFFF valid);  pixel: range u32 & 0xFFFFF mm, reflectivity byte 4,
//   signal u16 bytes 6-7, NIR u16 bytes 8-9.  Packet = 16 x (16 + 12 N + 4) bytes.
// RNG19_RFL8_SIG16_NIR16: 32-byte packet header (u16 packet_type = 1, u16 frame_id, u24 init_id,
//   u40 serial), columns of u64 timestamp | u16 measurement_id | u16 status (bit 0 valid) | N x 12
//   bytes (range bits 0..18 mm), 32-byte footer. Packet = 64 + 16 x (12 + 12 N) bytes.
//
// The SensorInfo is plain data filled from the metadata JSON at start-up (ouster_json target) or
// by the simulator; nothing here parses text.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "saflip/hal/lidar.hpp"

namespace saflip::drivers::ouster {

inline constexpr std::uint16_t kLidarPort = 7502;
inline constexpr std::uint16_t kImuPort = 7503;
inline constexpr std::uint32_t kEncoderTicksPerRev = 90112;

enum class Profile : std::uint8_t { kLegacy, kRng19Rfl8Sig16Nir16 };
const char* to_string(Profile p);

struct SensorInfo {
  Profile profile = Profile::kLegacy;
  std::uint32_t pixels_per_column = 0;  // N: 16, 32, 64 or 128
  std::uint32_t columns_per_frame = 0;  // W: 512, 1024 or 2048
  std::uint32_t columns_per_packet = 16;
  std::uint32_t column_window_first = 0, column_window_last = 0;  // inclusive, may wrap
  double frequency_hz = 10.0;
  std::vector<double> beam_altitude_deg;  // by beam (pixel index in the packet)
  std::vector<double> beam_azimuth_deg;
  std::vector<int> pixel_shift_by_row;  // informational: scans are not destaggered
  double lidar_origin_to_beam_origin_mm = 0.0;
  std::array<double, 16> lidar_to_sensor_transform{-1, 0, 0, 0,     0, -1, 0, 0,
                                                   0,  0, 1, 36.18, 0, 0,  0, 1};  // row-major, mm
  std::string prod_line;
  std::uint64_t serial = 0;   // 0 = unknown: not checked against RNG19 headers
  std::uint32_t init_id = 0;  // 0 = unknown
  std::uint16_t udp_port_lidar = kLidarPort;
  std::uint16_t udp_port_imu = kImuPort;
};

/// Checks a SensorInfo for internal consistency (sizes, angle counts, window). Returns false with
/// `what` pointing at a static description of the first problem. No allocation.
bool validate(const SensorInfo& info, const char*& what);

/// Byte sizes of one profile at N pixels.
struct PacketFormat {
  Profile profile = Profile::kLegacy;
  std::uint32_t pixels = 0;
  std::uint32_t columns_per_packet = 16;
  std::size_t header_bytes = 0, column_header_bytes = 0, column_footer_bytes = 0, footer_bytes = 0;
  std::size_t column_bytes = 0, packet_bytes = 0;
};
PacketFormat packet_format(Profile profile, std::uint32_t pixels, std::uint32_t columns_per_packet = 16);

struct ColumnFields {
  std::uint64_t timestamp_ns = 0;
  std::uint16_t measurement_id = 0;
  std::uint16_t frame_id = 0;       // LEGACY: per column; RNG19: the packet header's
  std::uint32_t encoder_count = 0;  // LEGACY only (RNG19: measurement_id x 90112 / W)
  std::uint32_t status = 0;
  bool valid = false;
};

struct PixelFields {
  std::uint32_t range_mm = 0;
  std::uint8_t reflectivity = 0;
  std::uint16_t signal = 0;
  std::uint16_t nir = 0;
};

/// Read-only view of one lidar packet. bind() checks the size (kWrongSize) and, for RNG19, the
/// packet type (kBadMarker); accessors then trust the indices they are given (c < columns, b < N).
/// No allocation, O(1) per access. Any thread.
class PacketView {
 public:
  bool bind(std::span<const std::uint8_t> payload, const PacketFormat& fmt, hal::LidarDrop& why);
  [[nodiscard]] ColumnFields column(std::uint32_t c) const;
  [[nodiscard]] PixelFields pixel(std::uint32_t c, std::uint32_t beam) const;
  [[nodiscard]] std::uint16_t frame_id() const;  // RNG19 header, or column 0's (LEGACY)
  [[nodiscard]] std::uint32_t init_id() const;   // RNG19 only (0 for LEGACY)
  [[nodiscard]] std::uint64_t serial() const;    // RNG19 only
  [[nodiscard]] const PacketFormat& format() const { return fmt_; }

 private:
  const std::uint8_t* p_ = nullptr;
  PacketFormat fmt_{};
};

/// One column to encode: the simulator's ranges in RING order (ring 0 = lowest beam).
struct ColumnInput {
  std::uint64_t timestamp_ns = 0;
  std::uint16_t measurement_id = 0;
  bool valid = true;
};

/// Ring of each beam and beam of each ring: beams sorted by altitude ascending (ties by beam
/// index), so ring 0 is the lowest. O(N^2) once at start-up; no allocation.
struct BeamOrder {
  std::array<std::uint8_t, 128> ring_of_beam{};
  std::array<std::uint8_t, 128> beam_of_ring{};
};
BeamOrder beam_order(const SensorInfo& info);

/// Writes one lidar packet of `info`'s profile. `columns` has columns_per_packet entries; their
/// ranges (metres) and reflectivities are columns_per_packet x N values, column-major in RING
/// order (index = column * N + ring), the layout of a decoded scan. A range <= 0, non-finite or
/// beyond the field's limit (1048 m LEGACY, 524 m RNG19) is written as no return. Signal and NIR
/// are written as 0; LEGACY encoder counts as measurement_id x 90112 / W. Returns false (out
/// untouched) when a span is too short or out is not exactly the packet size.
/// No allocation, O(N x columns). Any thread.
bool encode_packet(const SensorInfo& info, const BeamOrder& order, std::uint16_t frame_id,
                   std::span<const ColumnInput> columns, std::span<const float> ranges_m,
                   std::span<const std::uint8_t> reflectivity, std::span<std::uint8_t> out);

/// IMU packet (48 bytes, LEGACY; port 7503): three u64 timestamps then accel x/y/z in g and gyro
/// x/y/z in deg/s as float32.
struct ImuPacket {
  std::uint64_t system_ns = 0, accel_ns = 0, gyro_ns = 0;
  std::array<float, 3> accel_g{};
  std::array<float, 3> gyro_dps{};
};
inline constexpr std::size_t kImuPacketBytes = 48;
/// Checks size (kWrongSize) and finiteness (kBadField). No allocation, O(1).
bool decode_imu_packet(std::span<const std::uint8_t> payload, ImuPacket& out, hal::LidarDrop& why);
void encode_imu_packet(const ImuPacket& in, std::span<std::uint8_t, kImuPacketBytes> out);

}  // namespace saflip::drivers::ouster
