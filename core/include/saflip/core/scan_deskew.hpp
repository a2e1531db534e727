#pragma once
// Scan deskew (issue 11, section 3): a spinning LiDAR fires its points over a whole revolution
// (0.1 s at 600 rpm) while the vehicle moves and turns; a VLP-16 on a vehicle turning at 30 deg/s
// sees its last points 3 deg late (1 m at 20 m). ScanDeskew moves every point, by its own firing
// time, into the sensor frame at ONE reference time, so that one pose places the whole scan.
//
// Reference time: whatever the caller passes; the flight cycle passes the time of the pose
// estimate it places the scan with (FlightCycle, T_map_sensor at the scan's arrival). That is
// neither the scan's last firing nor its end stamp on purpose: the pose that places the scan is
// taken when the scan is polled, up to one cycle (20 ms at 50 Hz) plus the packet latency after
// the last firing - at 30 deg/s another 0.6 deg (21 cm at 20 m) that deskewing to the last firing
// would leave in. Deskewing to the pose's own time removes the sweep's skew and that latency in
// one step; points fired before or after it are moved forward or back alike.
//
// Motion model over the scan's window [min(first firing, t_ref), max(last firing, t_ref)]:
//   - rotation: the IMU's body angular rate (base_link FLU, rad/s), minus a constant bias,
//     integrated exactly (piecewise constant: a sample stamped t covers the interval since the
//     previous sample, as DroneCAN RawIMU's integration interval ends at its timestamp; after the
//     newest sample its rate is held);
//   - translation: the pose estimate's velocity in map, constant over the window (a multirotor at
//     inspection speed changes it by centimetres per second in 0.1 s).
// Bias: a constant the caller gives (DeskewParams::gyro_bias_rad_s, default zero: the rates are
// taken as the node reports them; see the README's paragraph on why not estimated at rest).
//
// Per point i fired at t_i (scan t0 + its time offset), with T_bs = T_base_sensor:
//   p_ref = T_bs^-1 * [R_b(t_ref)^T R_b(t_i), R_b(t_ref)^T v_map (t_i - t_ref)] * T_bs * p_i.
// The rotation is tabulated at knots every knot_step_ns over the window (exact integration
// between them) and interpolated linearly per point (error (w h)^2 / 8: 3e-8 rad at 30 deg/s and
// 1 ms), so a point costs two 3x3 products, not a rotation of its own.
//
// Refusals, each counted (DeskewCounters) with the scan left as it was:
//   - a scan whose valid points all carry time offset 0 (a source without per-point times);
//   - rates that do not cover the window: no sample within max_rate_gap_ns of every instant of
//     it (the IMU fell silent, or never spoke);
//   - a non-finite velocity, or a window longer than max_window_ns (a stale pose or a stalled
//     sensor: extrapolating that far is a guess, not a correction).
// Rates with a non-finite component, and rates older than the newest one, are refused by
// add_rate() and counted.
//
// Memory: init() allocates the rate history and the knot table; add_rate() and deskew() never
// allocate. Complexity: add_rate() O(1); deskew() O(points + knots + rates in the window).
// Thread context: one thread (the real-time loop's); not internally synchronised.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "saflip/core/pose.hpp"

namespace saflip::core {

struct DeskewParams {
  std::size_t rate_capacity = 1024;                           // rate samples kept (1 s at 1 kHz; the window is < 0.3 s)
  std::int64_t knot_step_ns = 1'000'000;                      // rotation table spacing
  std::int64_t max_window_ns = 500'000'000;                   // longest window deskewed (a 300 rpm scan is 0.2 s)
  std::int64_t max_rate_gap_ns = 50'000'000;                  // every instant of the window this close to a rate sample
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();  // subtracted from every rate
};

enum class DeskewResult : std::uint8_t {
  kDeskewed,       // every valid point moved to t_ref
  kNoTimeOffsets,  // all valid points at offset 0: passed through
  kNoRates,        // the rate history does not cover the window: passed through
  kBadMotion,      // non-finite velocity or window longer than max_window_ns: passed through
  kEmpty,          // no valid point: nothing to do
};

struct DeskewCounters {
  std::uint64_t scans_deskewed = 0;
  std::uint64_t scans_without_time_offsets = 0;
  std::uint64_t scans_without_rates = 0;
  std::uint64_t scans_bad_motion = 0;
  std::uint64_t rates_non_finite = 0;    // refused by add_rate()
  std::uint64_t rates_out_of_order = 0;  // refused by add_rate(): older than the newest kept
};

/// The motion a scan is deskewed with: the reference time and the pose there.
struct DeskewMotion {
  std::int64_t t_ref_ns = 0;                                       // the time every point is moved to
  Eigen::Quaterniond q_map_base = Eigen::Quaterniond::Identity();  // attitude at t_ref (rotates v_map into base)
  Eigen::Vector3d v_map_m_s = Eigen::Vector3d::Zero();             // velocity, constant over the window
};

/// The points of one organised scan, in the sensor frame (hal::LidarScan's arrays).
struct DeskewPoints {
  std::span<Eigen::Vector3f> xyz_sensor_m;     // moved in place
  std::span<const std::uint32_t> t_offset_ns;  // from the scan's first firing, same size
  std::span<const std::uint8_t> valid;         // 0: skipped (NaN), same size
  std::int64_t t0_ns = 0;                      // first firing (CLOCK_MONOTONIC)
};

class ScanDeskew {
 public:
  /// Sizes the rate history and the knot table. Allocates: call at start-up. False when a
  /// parameter is out of range (zero capacity, non-positive step or limits, window shorter than a
  /// step, non-finite bias).
  bool init(const DeskewParams& params, const Transform& T_base_sensor);

  /// Adds one rate sample (base_link FLU, rad/s) stamped t_ns. Refused and counted when a
  /// component is not finite or t_ns is older than the newest sample; a sample with the newest
  /// sample's stamp replaces it. The oldest sample is dropped when the history is full.
  /// No allocation, O(1).
  bool add_rate(std::int64_t t_ns, const Eigen::Vector3d& omega_base_rad_s);

  /// Moves every valid point to motion.t_ref_ns (see the header comment); on a refusal the points
  /// are left as they were. Returns what it did (also counted). No allocation,
  /// O(points + knots + rates in the window).
  DeskewResult deskew(const DeskewPoints& points, const DeskewMotion& motion);

  /// Forgets every rate (the IMU restarted, or time jumped). O(1).
  void clear_rates() {
    rate_count_ = 0;
    rate_head_ = 0;
  }

  [[nodiscard]] const DeskewCounters& counters() const { return counters_; }
  [[nodiscard]] const DeskewParams& params() const { return params_; }
  [[nodiscard]] std::size_t rate_count() const { return rate_count_; }

 private:
  struct Rate {
    std::int64_t t_ns = 0;
    Eigen::Vector3d omega_rad_s = Eigen::Vector3d::Zero();  // bias removed
  };
  // The sensor-frame transform from a knot's time to t_ref as a row-major 3 x 4 [A | c], with
  // A = R_sb R_b(t_ref)^T R_b(t_k) R_bs and c = R_sb R_b(t_ref)^T R_b(t_k) t_bs + t_sb, and its
  // difference to the next knot's: plain floats, so the per-point loop is scalar code the
  // compiler keeps in registers (Eigen's expression of the same left a call per point).
  struct Knot {
    std::array<float, 12> m{};
    std::array<float, 12> dm{};
  };

  [[nodiscard]] const Rate& rate(std::size_t i) const;  // i-th oldest
  /// Index of the oldest sample stamped after t (the one covering t), or rate_count_ when none.
  [[nodiscard]] std::size_t covering(std::int64_t t_ns) const;
  [[nodiscard]] bool covers(std::int64_t ta_ns, std::int64_t tb_ns) const;
  /// Rotation R_b(t_a)^T R_b(t_b) over [t_a, t_b], t_a <= t_b, from the rates; `cursor` is the
  /// covering sample of t_a and is advanced to that of t_b.
  Eigen::Matrix3d integrate(std::int64_t ta_ns, std::int64_t tb_ns, std::size_t& cursor) const;

  DeskewParams params_{};
  Eigen::Matrix3d R_bs_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_bs_ = Eigen::Vector3d::Zero();
  std::vector<Rate> rates_;    // ring, capacity params_.rate_capacity
  std::size_t rate_head_ = 0;  // index of the oldest
  std::size_t rate_count_ = 0;
  std::vector<Knot> knots_;                 // capacity max_window / step + 2
  std::vector<Eigen::Matrix3d> rotations_;  // R_b(ta)^T R_b(t_k) per knot, same capacity
  DeskewCounters counters_{};
};

}  // namespace saflip::core
