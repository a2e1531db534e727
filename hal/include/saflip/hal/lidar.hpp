#pragma once
// LiDAR source interface and the organised scan it fills (DESIGN 5).
//
// Layout of an organised scan: rings x columns, stored COLUMN-MAJOR, point (ring r, column c) at
// index c * rings + r, i.e. the order in which a spinning sensor's firings arrive. Each attribute
// is its own contiguous array (structure of arrays) so that xyz can be handed to the spatial index
// (core/spatial_index.hpp) as std::span<const Eigen::Vector3f> without a copy.
//
// Ring order: ring 0 is the LOWEST-elevation beam, ring rings-1 the highest. Velodyne lasers are
// sorted by vertical angle (VLP-16 laser 0 at -15 deg is ring 0, laser 15 at +15 deg ring 15);
// Ouster beams by beam_altitude_angles ascending (the metadata lists them descending, so beam 0 is
// usually the top ring). Columns follow azimuth in the sensor's rotation order; Ouster columns are
// measurement ids (staggered, not destaggered by pixel_shift_by_row: the arrival order).
//
// Invalid points (no return, lost packet, invalid column) have valid = 0 and xyz = quiet NaN, so
// that the spatial index skips them; their range_m is 0 and intensity 0.
//
// Storage is sized once by init() from the configured model (maximum rings x columns); reset()
// and the accessors never allocate. A scan is filled by one driver thread and then read by the
// real-time loop; it is not internally synchronised.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace saflip::hal {

/// Why a packet, column or datagram was dropped. Every driver counts by these reasons.
enum class LidarDrop : std::uint8_t {
  kWrongSize = 0,   // payload length is not the configured model's packet size
  kBadMarker,       // Velodyne block flag is not 0xEEFF; Ouster packet_type is not 1
  kWrongModel,      // product id / channel count / profile does not fit the configured model
  kBadReturnMode,   // Velodyne return-mode byte not 0x37/0x38/0x39, or not the configured mode
  kBadField,        // a field out of range (azimuth > 36000, measurement id >= columns, ...)
  kOutOfOrder,      // packet belongs to a scan already emitted
  kColumnOverflow,  // more columns than the preallocated capacity (sensor slowed or stalled)
  kInvalidColumn,   // Ouster column status says not valid (counted per column)
  kCount
};

inline constexpr const char* to_string(LidarDrop d) {
  switch (d) {
    case LidarDrop::kWrongSize:
      return "wrong_size";
    case LidarDrop::kBadMarker:
      return "bad_marker";
    case LidarDrop::kWrongModel:
      return "wrong_model";
    case LidarDrop::kBadReturnMode:
      return "bad_return_mode";
    case LidarDrop::kBadField:
      return "bad_field";
    case LidarDrop::kOutOfOrder:
      return "out_of_order";
    case LidarDrop::kColumnOverflow:
      return "column_overflow";
    case LidarDrop::kInvalidColumn:
      return "invalid_column";
    case LidarDrop::kCount:
      break;
  }
  return "unknown";
}

inline constexpr std::size_t kLidarDropCount = static_cast<std::size_t>(LidarDrop::kCount);

/// Driver counters since start-up. Plain data; read by the health monitor.
struct LidarCounters {
  std::uint64_t packets_received = 0;  // packets handed to the decoder
  std::uint64_t packets_decoded = 0;   // packets accepted into a scan
  std::uint64_t scans_complete = 0;
  std::uint64_t scans_partial = 0;
  std::uint64_t lost_packets = 0;  // inferred from gaps (timestamps / measurement ids)
  std::uint64_t lost_columns = 0;  // columns left invalid because their packet never came
  std::array<std::uint64_t, kLidarDropCount> drops{};

  void count(LidarDrop d, std::uint64_t n = 1) { drops[static_cast<std::size_t>(d)] += n; }
  [[nodiscard]] std::uint64_t dropped(LidarDrop d) const { return drops[static_cast<std::size_t>(d)]; }
};

/// Per-scan metadata.
struct LidarScanMeta {
  std::uint64_t sequence = 0;       // emitted scans since start-up, from 0
  std::int64_t sensor_time_ns = 0;  // sensor clock of the first column (Velodyne: ns past the hour)
  std::int64_t t_ns = 0;            // kernel receive time of the first packet (CLOCK_MONOTONIC)
  bool complete = false;            // start and end of the revolution seen, nothing lost
  std::uint32_t packets_used = 0;
  std::uint32_t lost_packets = 0;
  std::uint32_t lost_columns = 0;
  std::uint32_t frame_id = 0;  // Ouster frame id; Velodyne: low 32 bits of sequence
};

class LidarScan {
 public:
  /// Sizes storage for at most max_rings x max_columns points. Allocates: call at start-up.
  /// Returns false for a zero size. Leaves an empty (0 x 0) scan.
  bool init(std::uint32_t max_rings, std::uint32_t max_columns) {
    if (max_rings == 0 || max_columns == 0) {
      return false;
    }
    const std::size_t n = static_cast<std::size_t>(max_rings) * max_columns;
    xyz_.assign(n, nan_point());
    range_m_.assign(n, 0.0F);
    intensity_.assign(n, 0);
    t_offset_ns_.assign(n, 0);
    valid_.assign(n, 0);
    max_rings_ = max_rings;
    max_columns_ = max_columns;
    rings_ = 0;
    columns_ = 0;
    return true;
  }

  /// Starts an empty scan of `rings` rings (no columns yet). No allocation, O(1).
  /// Returns false when rings exceeds the capacity.
  bool reset(std::uint32_t rings) {
    if (rings == 0 || rings > max_rings_) {
      return false;
    }
    rings_ = rings;
    columns_ = 0;
    meta = LidarScanMeta{};
    return true;
  }

  /// Appends `count` invalid columns (NaN) and returns the first new column index, or -1 when the
  /// capacity would be exceeded (nothing appended). No allocation, O(count * rings).
  std::int64_t append_invalid_columns(std::uint32_t count) {
    if (static_cast<std::uint64_t>(columns_) + count > column_capacity()) {
      return -1;
    }
    const std::uint32_t first = columns_;
    columns_ += count;
    for (std::uint32_t c = first; c < columns_; ++c) {
      invalidate_column(c);
    }
    return first;
  }

  /// Sets the column count directly, all new columns invalid (used by drivers with a fixed grid).
  /// Returns false when it exceeds the capacity. No allocation, O(columns * rings).
  bool set_invalid_grid(std::uint32_t columns) {
    if (columns > column_capacity()) {
      return false;
    }
    columns_ = columns;
    for (std::uint32_t c = 0; c < columns_; ++c) {
      invalidate_column(c);
    }
    return true;
  }

  /// Sets the column count WITHOUT touching the points: for drivers that write every column of a
  /// fixed grid themselves (and invalidate the ones that never arrived). Returns false when it
  /// exceeds the capacity. No allocation, O(1).
  bool set_columns_unfilled(std::uint32_t columns) {
    if (columns > column_capacity()) {
      return false;
    }
    columns_ = columns;
    return true;
  }

  /// Marks every point of column c invalid. No allocation, O(rings).
  void invalidate_column(std::uint32_t c) {
    const std::size_t base = static_cast<std::size_t>(c) * rings_;
    for (std::uint32_t r = 0; r < rings_; ++r) {
      set_invalid(base + r, 0);
    }
  }

  void set_invalid(std::size_t i, std::uint32_t t_offset_ns) {
    xyz_[i] = nan_point();
    range_m_[i] = 0.0F;
    intensity_[i] = 0;
    t_offset_ns_[i] = t_offset_ns;
    valid_[i] = 0;
  }
  void set_point(std::size_t i, const Eigen::Vector3f& xyz_m, float range_m, std::uint16_t intensity,
                 std::uint32_t t_offset_ns) {
    xyz_[i] = xyz_m;
    range_m_[i] = range_m;
    intensity_[i] = intensity;
    t_offset_ns_[i] = t_offset_ns;
    valid_[i] = 1;
  }

  /// Copies another scan's points and metadata. Returns false (this scan untouched) when it does
  /// not fit this scan's storage. No allocation, O(other.size()).
  bool copy_from(const LidarScan& other) {
    if (other.size() > xyz_.size() || other.rings_ == 0) {
      return false;
    }
    const std::size_t n = other.size();
    std::copy_n(other.xyz_.begin(), n, xyz_.begin());
    std::copy_n(other.range_m_.begin(), n, range_m_.begin());
    std::copy_n(other.intensity_.begin(), n, intensity_.begin());
    std::copy_n(other.t_offset_ns_.begin(), n, t_offset_ns_.begin());
    std::copy_n(other.valid_.begin(), n, valid_.begin());
    rings_ = other.rings_;
    columns_ = other.columns_;
    meta = other.meta;
    return true;
  }

  /// Raw pointers to every attribute (whole capacity) for a driver's per-point loop: held in
  /// locals, stores through `valid` (a char type, which may alias anything) do not force the
  /// compiler to reload the other arrays' addresses after every point. Write points at index().
  struct RawPoints {
    Eigen::Vector3f* xyz_m;
    float* range_m;
    std::uint16_t* intensity;
    std::uint32_t* t_offset_ns;
    std::uint8_t* valid;
  };
  [[nodiscard]] RawPoints raw_points() {
    return {xyz_.data(), range_m_.data(), intensity_.data(), t_offset_ns_.data(), valid_.data()};
  }

  [[nodiscard]] std::uint32_t rings() const { return rings_; }
  [[nodiscard]] std::uint32_t columns() const { return columns_; }
  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(rings_) * columns_; }
  [[nodiscard]] std::uint32_t max_rings() const { return max_rings_; }
  [[nodiscard]] std::uint32_t max_columns() const { return max_columns_; }
  /// Columns that fit at the current ring count (more than max_columns when rings < max_rings).
  [[nodiscard]] std::uint32_t column_capacity() const {
    return rings_ == 0 ? 0 : static_cast<std::uint32_t>(xyz_.size() / rings_);
  }
  [[nodiscard]] std::size_t index(std::uint32_t ring, std::uint32_t column) const {
    return static_cast<std::size_t>(column) * rings_ + ring;
  }

  // Views over the first size() points. No allocation.
  [[nodiscard]] std::span<const Eigen::Vector3f> xyz_m() const { return {xyz_.data(), size()}; }
  [[nodiscard]] std::span<const float> range_m() const { return {range_m_.data(), size()}; }
  [[nodiscard]] std::span<const std::uint16_t> intensity() const { return {intensity_.data(), size()}; }
  [[nodiscard]] std::span<const std::uint32_t> t_offset_ns() const { return {t_offset_ns_.data(), size()}; }
  [[nodiscard]] std::span<const std::uint8_t> valid() const { return {valid_.data(), size()}; }
  /// Number of valid points. O(size).
  [[nodiscard]] std::size_t valid_count() const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < size(); ++i) {
      n += valid_[i];
    }
    return n;
  }

  LidarScanMeta meta;

  static Eigen::Vector3f nan_point() {
    const float q = std::numeric_limits<float>::quiet_NaN();
    return {q, q, q};
  }

 private:
  std::vector<Eigen::Vector3f> xyz_;
  std::vector<float> range_m_;
  std::vector<std::uint16_t> intensity_;
  std::vector<std::uint32_t> t_offset_ns_;
  std::vector<std::uint8_t> valid_;
  std::uint32_t max_rings_ = 0, max_columns_ = 0;
  std::uint32_t rings_ = 0, columns_ = 0;
};

/// What a LiDAR source reports from one poll.
enum class LidarPoll : std::uint8_t {
  kNothing,  // no new scan (maybe packets were consumed)
  kScan,     // `out` now holds a new scan (complete or partial: see out.meta.complete)
  kError,    // the source failed (socket error); counters say more
};

/// A LiDAR delivering organised scans: a real sensor over UDP, a capture or the simulator.
class LidarSource {
 public:
  virtual ~LidarSource() = default;
  /// Consumes what has arrived and, when a scan completed, copies it into `out` (which must have
  /// been init()ed with at least rings() x max_columns()). Non-blocking; no allocation; called
  /// from the real-time thread.
  virtual LidarPoll poll(LidarScan& out) = 0;
  [[nodiscard]] virtual const LidarCounters& counters() const = 0;
  [[nodiscard]] virtual std::uint32_t rings() const = 0;
  [[nodiscard]] virtual std::uint32_t max_columns() const = 0;
};

}  // namespace saflip::hal
