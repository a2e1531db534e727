#include "saflip/ouster/ouster_packet.hpp"

#include <bit>
#include <cmath>
#include <cstring>

#include "saflip/lidar/bytes.hpp"

namespace saflip::drivers::ouster {
namespace {

using lidar::le16;
using lidar::le24;
using lidar::le32;
using lidar::le40;
using lidar::le64;

constexpr std::uint32_t kLegacyRangeMask = 0xFFFFFU;  // 20 bits
constexpr std::uint32_t kRng19RangeMask = 0x7FFFFU;   // 19 bits

bool is_pow_channels(std::uint32_t n) {
  return n == 16 || n == 32 || n == 64 || n == 128;
}

}  // namespace

const char* to_string(Profile p) {
  switch (p) {
    case Profile::kLegacy:
      return "LEGACY";
    case Profile::kRng19Rfl8Sig16Nir16:
      return "RNG19_RFL8_SIG16_NIR16";
  }
  return "unknown";
}

bool validate(const SensorInfo& info, const char*& what) {
  if (!is_pow_channels(info.pixels_per_column)) {
    what = "pixels_per_column must be 16, 32, 64 or 128";
    return false;
  }
  if (info.beam_altitude_deg.size() != info.pixels_per_column ||
      info.beam_azimuth_deg.size() != info.pixels_per_column) {
    what = "beam_altitude_angles and beam_azimuth_angles must each have pixels_per_column entries";
    return false;
  }
  if (info.columns_per_frame != 512 && info.columns_per_frame != 1024 && info.columns_per_frame != 2048) {
    what = "columns_per_frame must be 512, 1024 or 2048";
    return false;
  }
  if (info.columns_per_packet != 16 && !(info.profile != Profile::kLegacy && info.columns_per_packet == 8)) {
    what = "columns_per_packet must be 16 (LEGACY) or 8/16";
    return false;
  }
  if (info.column_window_first >= info.columns_per_frame || info.column_window_last >= info.columns_per_frame) {
    what = "column_window must lie inside 0 .. columns_per_frame - 1";
    return false;
  }
  if (!info.pixel_shift_by_row.empty() && info.pixel_shift_by_row.size() != info.pixels_per_column) {
    what = "pixel_shift_by_row must have pixels_per_column entries";
    return false;
  }
  for (std::size_t i = 0; i < info.pixels_per_column; ++i) {
    if (!std::isfinite(info.beam_altitude_deg[i]) || std::fabs(info.beam_altitude_deg[i]) > 90.0 ||
        !std::isfinite(info.beam_azimuth_deg[i]) || std::fabs(info.beam_azimuth_deg[i]) > 180.0) {
      what = "beam angles must be finite degrees (altitude within +-90, azimuth within +-180)";
      return false;
    }
  }
  const auto& t = info.lidar_to_sensor_transform;
  for (double v : t) {
    if (!std::isfinite(v)) {
      what = "lidar_to_sensor_transform must be finite";
      return false;
    }
  }
  if (t[12] != 0 || t[13] != 0 || t[14] != 0 || t[15] != 1) {
    what = "lidar_to_sensor_transform last row must be 0 0 0 1";
    return false;
  }
  if (!std::isfinite(info.lidar_origin_to_beam_origin_mm) || info.lidar_origin_to_beam_origin_mm < 0 ||
      info.lidar_origin_to_beam_origin_mm > 1000) {
    what = "lidar_origin_to_beam_origin_mm must be within 0 .. 1000";
    return false;
  }
  if (!(info.frequency_hz > 0.0 && info.frequency_hz <= 100.0)) {
    what = "frequency must be within 0 .. 100 Hz";
    return false;
  }
  return true;
}

PacketFormat packet_format(Profile profile, std::uint32_t pixels, std::uint32_t columns_per_packet) {
  PacketFormat f;
  f.profile = profile;
  f.pixels = pixels;
  f.columns_per_packet = columns_per_packet;
  if (profile == Profile::kLegacy) {
    f.column_header_bytes = 16;
    f.column_footer_bytes = 4;
  } else {
    f.header_bytes = 32;
    f.column_header_bytes = 12;
    f.footer_bytes = 32;
  }
  f.column_bytes = f.column_header_bytes + std::size_t{12} * pixels + f.column_footer_bytes;
  f.packet_bytes = f.header_bytes + columns_per_packet * f.column_bytes + f.footer_bytes;
  return f;
}

bool PacketView::bind(std::span<const std::uint8_t> payload, const PacketFormat& fmt, hal::LidarDrop& why) {
  if (payload.size() != fmt.packet_bytes || fmt.packet_bytes == 0) {
    why = hal::LidarDrop::kWrongSize;
    return false;
  }
  if (fmt.profile != Profile::kLegacy && le16(payload.data()) != 1) {
    why = hal::LidarDrop::kBadMarker;
    return false;
  }
  p_ = payload.data();
  fmt_ = fmt;
  return true;
}

ColumnFields PacketView::column(std::uint32_t c) const {
  const std::uint8_t* col = p_ + fmt_.header_bytes + c * fmt_.column_bytes;
  ColumnFields f;
  f.timestamp_ns = le64(col);
  f.measurement_id = le16(col + 8);
  if (fmt_.profile == Profile::kLegacy) {
    f.frame_id = le16(col + 10);
    f.encoder_count = le32(col + 12);
    f.status = le32(col + fmt_.column_bytes - 4);
    f.valid = f.status == 0xFFFFFFFFU;
  } else {
    f.frame_id = le16(p_ + 2);
    f.status = le16(col + 10);
    f.valid = (f.status & 1U) != 0;
  }
  return f;
}

PixelFields PacketView::pixel(std::uint32_t c, std::uint32_t beam) const {
  const std::uint8_t* px =
      p_ + fmt_.header_bytes + c * fmt_.column_bytes + fmt_.column_header_bytes + std::size_t{12} * beam;
  PixelFields f;
  f.range_mm = le32(px) & (fmt_.profile == Profile::kLegacy ? kLegacyRangeMask : kRng19RangeMask);
  f.reflectivity = px[4];
  f.signal = le16(px + 6);
  f.nir = le16(px + 8);
  return f;
}

std::uint16_t PacketView::frame_id() const {
  return fmt_.profile == Profile::kLegacy ? le16(p_ + 10) : le16(p_ + 2);
}
std::uint32_t PacketView::init_id() const {
  return fmt_.profile == Profile::kLegacy ? 0 : le24(p_ + 4);
}
std::uint64_t PacketView::serial() const {
  return fmt_.profile == Profile::kLegacy ? 0 : le40(p_ + 7);
}

BeamOrder beam_order(const SensorInfo& info) {
  BeamOrder o;
  const std::size_t n = std::min<std::size_t>(info.beam_altitude_deg.size(), 128);
  for (std::size_t b = 0; b < n; ++b) {
    std::uint8_t below = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double ak = info.beam_altitude_deg[k];
      const double ab = info.beam_altitude_deg[b];
      if (ak < ab || (ak == ab && k < b)) {
        ++below;
      }
    }
    o.ring_of_beam[b] = below;
    o.beam_of_ring[below] = static_cast<std::uint8_t>(b);
  }
  return o;
}

bool encode_packet(const SensorInfo& info, const BeamOrder& order, std::uint16_t frame_id,
                   std::span<const ColumnInput> columns, std::span<const float> ranges_m,
                   std::span<const std::uint8_t> reflectivity, std::span<std::uint8_t> out) {
  const std::uint32_t n = info.pixels_per_column;
  const PacketFormat fmt = packet_format(info.profile, n, info.columns_per_packet);
  const std::size_t values = static_cast<std::size_t>(fmt.columns_per_packet) * n;
  if (out.size() != fmt.packet_bytes || columns.size() < fmt.columns_per_packet || ranges_m.size() < values ||
      reflectivity.size() < values || n == 0 || n > 128 || info.columns_per_frame == 0) {
    return false;
  }
  const bool legacy = info.profile == Profile::kLegacy;
  const double limit_mm = legacy ? kLegacyRangeMask : kRng19RangeMask;
  std::memset(out.data(), 0, out.size());
  std::uint8_t* p = out.data();
  if (!legacy) {
    lidar::put_le16(p, 1);
    lidar::put_le16(p + 2, frame_id);
    lidar::put_le24(p + 4, info.init_id);
    lidar::put_le40(p + 7, info.serial);
  }
  for (std::uint32_t c = 0; c < fmt.columns_per_packet; ++c) {
    std::uint8_t* col = p + fmt.header_bytes + c * fmt.column_bytes;
    const ColumnInput& in = columns[c];
    lidar::put_le64(col, in.timestamp_ns);
    lidar::put_le16(col + 8, in.measurement_id);
    if (legacy) {
      lidar::put_le16(col + 10, frame_id);
      lidar::put_le32(col + 12, static_cast<std::uint32_t>(static_cast<std::uint64_t>(in.measurement_id) *
                                                           kEncoderTicksPerRev / info.columns_per_frame));
      lidar::put_le32(col + fmt.column_bytes - 4, in.valid ? 0xFFFFFFFFU : 0U);
    } else {
      lidar::put_le16(col + 10, in.valid ? 1 : 0);
    }
    for (std::uint32_t ring = 0; ring < n; ++ring) {
      const std::uint32_t beam = order.beam_of_ring[ring];
      std::uint8_t* px = col + fmt.column_header_bytes + std::size_t{12} * beam;
      const float r = ranges_m[c * n + ring];
      std::uint32_t mm = 0;
      if (r > 0.0F && std::isfinite(r)) {
        const double v = std::round(static_cast<double>(r) * 1000.0);
        mm = v <= limit_mm ? static_cast<std::uint32_t>(v) : 0U;
      }
      lidar::put_le32(px, mm);
      px[4] = reflectivity[c * n + ring];
    }
  }
  return true;
}

bool decode_imu_packet(std::span<const std::uint8_t> payload, ImuPacket& out, hal::LidarDrop& why) {
  if (payload.size() != kImuPacketBytes) {
    why = hal::LidarDrop::kWrongSize;
    return false;
  }
  const std::uint8_t* p = payload.data();
  out.system_ns = le64(p);
  out.accel_ns = le64(p + 8);
  out.gyro_ns = le64(p + 16);
  for (std::size_t i = 0; i < 3; ++i) {
    out.accel_g[i] = std::bit_cast<float>(le32(p + 24 + 4 * i));
    out.gyro_dps[i] = std::bit_cast<float>(le32(p + 36 + 4 * i));
    if (!std::isfinite(out.accel_g[i]) || !std::isfinite(out.gyro_dps[i])) {
      why = hal::LidarDrop::kBadField;
      return false;
    }
  }
  return true;
}

void encode_imu_packet(const ImuPacket& in, std::span<std::uint8_t, kImuPacketBytes> out) {
  std::uint8_t* p = out.data();
  lidar::put_le64(p, in.system_ns);
  lidar::put_le64(p + 8, in.accel_ns);
  lidar::put_le64(p + 16, in.gyro_ns);
  for (std::size_t i = 0; i < 3; ++i) {
    lidar::put_le32(p + 24 + 4 * i, std::bit_cast<std::uint32_t>(in.accel_g[i]));
    lidar::put_le32(p + 36 + 4 * i, std::bit_cast<std::uint32_t>(in.gyro_dps[i]));
  }
}

}  // namespace saflip::drivers::ouster
