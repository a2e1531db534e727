#pragma once
// Velodyne scan assembly: decoded packets in, organised 16 x columns scans out (hal/lidar.hpp).
//
// Columns are firing sequences (two per block in single-return mode, two per block pair in dual
// mode), in arrival order. Each column's azimuth is interpolated with one packet-wide rotation
// rate, ((az[last] - az[0]) mod 36000) over the time between those blocks (velodyne_decoder's
// method: robust to the dual-mode pairs that break ros-drivers' per-block difference), plus each
// laser's firing offset. A scan ends on the azimuth wrap (the column azimuth jumps back by more
// than half a turn); the columns after the wrap start the next scan.
//
// Lost packets are inferred from the timestamp step (one packet = 12 x 110.592 us single, half
// that dual); each lost packet leaves its columns invalid (NaN) and is counted. A scan is complete
// when it began at a wrap, ended at a wrap and lost nothing; the first scan after start-up, a scan
// cut by a time jump, one that outgrew the buffer (the sensor slowed below min_rpm or stopped:
// counted kColumnOverflow) and one flushed at the end of a capture are partial.
//
// Points: ROS / REP-103 sensor frame, x toward azimuth 0, y left, z up; the azimuth runs
// clockwise seen from above: x = r cos(w) cos(a), y = -r cos(w) sin(a), z = r sin(w) (DESIGN 5).
// Time offsets are from the scan's first firing, in ns. Sensor time: ns past the top of the hour.

#include <array>
#include <cstdint>
#include <vector>

#include "saflip/hal/lidar.hpp"
#include "saflip/velodyne/velodyne_packet.hpp"

namespace saflip::drivers::velodyne {

enum class DualPick : std::uint8_t { kLast, kStrongest };

struct ScanConfig {
  Model model = Model::kVlp16;
  /// Slowest rotation to size buffers for (VLP-16: 300..1200 rpm).
  double min_rpm = 300.0;
  /// Which return of a dual-mode pair fills the scan (even blocks last, odd blocks strongest).
  DualPick dual_pick = DualPick::kStrongest;
  /// A timestamp step longer than this starts a new (partial) scan instead of inventing columns.
  std::uint32_t max_gap_us = 200'000;
};

class ScanAssembler {
 public:
  /// Allocates both scan buffers and the azimuth tables. Call once at start-up. Returns false for a
  /// min_rpm outside 60..1200.
  bool init(const ScanConfig& cfg);

  /// Adds one decoded packet received at `t_recv_ns` (CLOCK_MONOTONIC). Returns true when a scan
  /// was finished by this packet: read it with completed() before the next add() or flush().
  /// At most one scan is finished per packet (a second wrap in one packet is a malformed packet:
  /// counted kBadField, rest of the packet dropped). No allocation, O(columns per packet).
  /// Not thread-safe; one driver thread.
  bool add(const Packet& pkt, std::int64_t t_recv_ns);

  /// Ends the scan in progress (end of capture, sensor stopped) as partial. Returns true when it
  /// held at least one column. No allocation.
  bool flush();

  /// Forgets the scan in progress, the timing history and the counters (sensor restarted).
  /// No allocation, O(1).
  void reset();

  [[nodiscard]] const hal::LidarScan& completed() const { return scans_[done_]; }
  [[nodiscard]] const hal::LidarCounters& counters() const { return counters_; }
  hal::LidarCounters& counters() { return counters_; }
  /// Rotation rate from the last packet's azimuths (0 before the first packet).
  [[nodiscard]] double rpm() const { return rpm_; }
  [[nodiscard]] ReturnMode last_mode() const { return last_mode_; }
  [[nodiscard]] std::uint32_t max_columns() const { return max_columns_; }
  [[nodiscard]] const ScanConfig& config() const { return cfg_; }

 private:
  void begin_scan(bool at_wrap, std::int64_t t_recv_ns, std::uint32_t packet_us, std::uint32_t first_offset_ns);
  void finish_scan(bool ended_at_wrap);
  std::uint32_t offset_in_scan_ns(std::uint32_t packet_us, std::uint32_t in_packet_ns) const;

  ScanConfig cfg_{};
  std::array<hal::LidarScan, 2> scans_{};
  std::size_t cur_ = 0, done_ = 1;
  std::vector<float> cos_az_, sin_az_;  // by azimuth in 0.01 deg
  std::array<float, kLasers> cos_vert_{}, sin_vert_{};
  std::array<std::uint8_t, kLasers> ring_of_laser_{};
  std::uint32_t max_columns_ = 0;
  hal::LidarCounters counters_{};
  std::uint64_t sequence_ = 0;

  bool in_scan_ = false;
  bool started_at_wrap_ = false;
  bool have_prev_ = false;
  std::uint32_t prev_packet_us_ = 0;
  std::int32_t prev_column_az_ = 0;
  std::uint32_t scan_start_us_ = 0;         // packet timestamp of the scan's first column
  std::uint32_t scan_start_offset_ns_ = 0;  // that column's offset inside its packet
  std::uint32_t scan_packets_ = 0;
  std::uint32_t scan_lost_packets_ = 0;
  std::uint32_t scan_lost_columns_ = 0;
  double rpm_ = 0.0;
  ReturnMode last_mode_ = ReturnMode::kStrongest;
};

}  // namespace saflip::drivers::velodyne
