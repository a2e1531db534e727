#pragma once
// Ouster scan assembly: lidar packets in, organised N x W scans out (hal/lidar.hpp).
//
// Column c of the scan is measurement id c (arrival order; not destaggered). Ring r is the beam
// with the r-th lowest altitude. A scan ends when the frame id changes or when the last column of
// the column window arrives (no need to wait a packet for the next frame); columns of the window
// that never arrived stay invalid and are counted as lost (lost packets = lost columns / columns
// per packet, rounded up). Columns whose status says invalid are counted (kInvalidColumn) and stay
// invalid. A scan is complete when every window column arrived. A packet of a frame already
// emitted is dropped as kOutOfOrder.
//
// XYZ (OS1 manual; ouster_core xyzlut.cpp), in mm then the lidar_to_sensor_transform, then metres:
//   theta_e = 2 pi (1 - c / W), theta_a = -2 pi az_i / 360, phi = 2 pi alt_i / 360,
//   x = (r - n) cos(theta_e + theta_a) cos(phi) + n cos(theta_e)
//   y = (r - n) sin(theta_e + theta_a) cos(phi) + n sin(theta_e)
//   z = (r - n) sin(phi)
// with n = lidar_origin_to_beam_origin_mm. Range 0 is no return (NaN, not the SDK's zero point).
// Time offsets: column timestamp minus the scan's first received column timestamp, in ns.
// Intensity: the reflectivity byte.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "saflip/hal/lidar.hpp"
#include "saflip/ouster/ouster_packet.hpp"

namespace saflip::drivers::ouster {

class ScanAssembler {
 public:
  /// Validates `info` and precomputes beam and column tables; allocates both scans (N x W).
  /// Start-up only. Returns false with `what` set when info is invalid.
  bool init(const SensorInfo& info, const char*& what);

  /// Checks and adds one lidar packet received at `t_recv_ns`. Returns true when a scan was
  /// finished: read it with completed() before the next add() or flush(). Drops are counted by
  /// reason (kWrongSize, kBadMarker, kWrongModel for a foreign serial/init id, kBadField for a
  /// measurement id >= W or mixed frame ids, kOutOfOrder, kInvalidColumn per column).
  /// No allocation, O(N x columns per packet). One driver thread.
  bool add(std::span<const std::uint8_t> payload, std::int64_t t_recv_ns);

  /// Ends the scan in progress (end of capture). Returns true when one was emitted.
  bool flush();

  /// Forgets the scan in progress, the last emitted frame and the counters (sensor restarted).
  /// No allocation, O(1).
  void reset();

  /// The sensor-frame point of beam `beam` at column `column` for a raw range (mm), in metres,
  /// by the formula above. For the simulator and tests. No allocation, O(1).
  [[nodiscard]] Eigen::Vector3f point_m(std::uint32_t beam, std::uint32_t column, std::uint32_t range_mm) const;

  [[nodiscard]] const hal::LidarScan& completed() const { return scans_[done_]; }
  [[nodiscard]] const hal::LidarCounters& counters() const { return counters_; }
  [[nodiscard]] const SensorInfo& info() const { return info_; }
  [[nodiscard]] const PacketFormat& format() const { return fmt_; }
  [[nodiscard]] const BeamOrder& order() const { return order_; }
  [[nodiscard]] std::uint32_t window_columns() const { return window_columns_; }

 private:
  static constexpr std::size_t kMaxPixels = 128;  // validate() allows 16, 32, 64 or 128 beams
  /// One valid column's points into `out` at `base` (its first point); prefetches `next_column`
  /// (the packet's next column, or nullptr). No allocation, O(N).
  void decode_column(const std::uint8_t* pixels, const std::uint8_t* next_column, std::uint32_t m,
                     std::uint32_t range_mask, std::uint32_t t_off, const hal::LidarScan::RawPoints& out,
                     std::size_t base);
  void begin_scan(std::uint16_t frame_id, std::int64_t t_recv_ns);
  void finish_scan();
  [[nodiscard]] bool in_window(std::uint32_t c) const;

  SensorInfo info_{};
  PacketFormat fmt_{};
  BeamOrder order_{};
  std::array<hal::LidarScan, 2> scans_{};
  std::size_t cur_ = 0, done_ = 1;
  std::vector<float> cos_enc_, sin_enc_;   // by column
  std::vector<Eigen::Vector3f> offset_m_;  // by column: R n (cos, sin, 0) + t, in m
  // Per beam, the formula regrouped so a point costs three multiply-adds per axis:
  //   p_m = (r - n) * (cos(theta_e) u + sin(theta_e) v + w) + offset(column)
  // with u, v, w already rotated by lidar_to_sensor and scaled to metres (derivation in .cpp).
  // Stored in RING order, one array per component (structure of arrays): the hot loop reads a
  // column's pixels into ring order first, then computes its points four at a time (SIMD) and
  // writes the scan at consecutive addresses.
  enum Axis : std::size_t { kUx, kUy, kUz, kVx, kVy, kVz, kWx, kWy, kWz, kAxes };
  std::array<std::vector<float>, kAxes> ring_axes_;  // [axis][ring]
  struct ColumnScratch {                             // one column between decode_column's passes, by ring
    std::array<std::int32_t, kMaxPixels> range_mm{};
    std::array<std::uint8_t, kMaxPixels> reflectivity{};
    std::array<float, kMaxPixels> x_m{}, y_m{}, z_m{};
  };
  ColumnScratch scratch_;
  Eigen::Matrix3f rot_ = Eigen::Matrix3f::Identity();  // lidar_to_sensor rotation
  Eigen::Vector3f trans_mm_ = Eigen::Vector3f::Zero();
  float n_mm_ = 0.0F;
  std::vector<std::uint8_t> received_;  // by column, this scan
  std::uint32_t window_columns_ = 0;
  std::uint32_t received_count_ = 0;
  std::uint32_t packets_ = 0;
  bool in_scan_ = false;
  bool have_emitted_ = false;
  std::uint16_t frame_id_ = 0, last_emitted_frame_ = 0;
  std::uint64_t first_ts_ns_ = 0;
  bool have_first_ts_ = false;
  std::uint64_t sequence_ = 0;
  hal::LidarCounters counters_{};
};

}  // namespace saflip::drivers::ouster
