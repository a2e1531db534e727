#pragma once
// Test doubles for the flight cycle and the flight application (DESIGN 6): an ideal autopilot
// that lands exactly on each reference (or ignores them, as one not in the companion's mode
// does), a LiDAR that ray-casts a plane wall from the vehicle's pose, and an IMU that can fall
// silent. None allocates after construction.

#include <cmath>
#include <numbers>

#include "saflip/hal/imu.hpp"
#include "saflip/hal/lidar.hpp"
#include "saflip/hal/pose.hpp"
#include "saflip/hal/reference.hpp"

namespace saflip::test {

using saflip::core::ViewPose;

inline constexpr double kWallX = 25.0;

// An ideal autopilot: the pose is wherever the last reference said.
class IdealVehicle final : public saflip::hal::PoseSource, public saflip::hal::ReferenceSink {
 public:
  explicit IdealVehicle(const ViewPose& start) : pose_(start) {}
  bool latest(saflip::hal::PoseEstimate& out) override {
    out.t_ns = now_ns;
    out.pose = pose_.to_pose();
    out.valid = true;
    out.reset_epoch = epoch;
    return true;
  }
  bool send(const saflip::hal::Reference& ref) override {
    if (refuse) {
      last = ref;
      return false;  // a full link: the autopilot never sees the reference
    }
    if (follow) {
      pose_ = ref.pose;
    }
    last = ref;
    ++sent;
    return true;
  }
  [[nodiscard]] const ViewPose& pose() const { return pose_; }
  void move_to(const ViewPose& p) { pose_ = p; }
  std::int64_t now_ns = 0;
  std::uint64_t sent = 0;
  std::uint32_t epoch = 0;
  bool follow = true;   // false: the autopilot ignores references (not in the companion's mode)
  bool refuse = false;  // true: send() fails, as a full link does
  saflip::hal::Reference last{};

 private:
  ViewPose pose_;
};

// A 32 x 720 LiDAR at base_link that sees the plane wall x = kWallX, a new scan every poll. With
// `timed`, the scan was fired over the 0.1 s before the poll (column c at c x 0.1 s / 720, the
// scan stamped 0.1 s before now), as a spinning sensor's is; otherwise every offset is 0.
class WallLidar final : public saflip::hal::LidarSource {
 public:
  explicit WallLidar(const IdealVehicle& v) : vehicle_(v) { scan_.init(kRings, kColumns); }
  saflip::hal::LidarPoll poll(saflip::hal::LidarScan& out) override {
    const ViewPose& p = vehicle_.pose();
    scan_.reset(kRings);
    scan_.set_invalid_grid(kColumns);
    for (std::uint32_t c = 0; c < kColumns; ++c) {
      const double az = 2.0 * std::numbers::pi * c / kColumns;
      for (std::uint32_t r = 0; r < kRings; ++r) {
        const double el = (-30.0 + 60.0 * r / (kRings - 1)) * std::numbers::pi / 180.0;
        const Eigen::Vector3d d_base(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
        const Eigen::Vector3d d_map = saflip::core::quat_from_yaw(p.yaw_rad) * d_base;
        if (d_map.x() <= 1e-6) {
          continue;
        }
        const double range = (kWallX - p.p_map_m.x()) / d_map.x();
        if (range > 0.0 && range < 120.0) {
          const std::uint32_t t_off = timed ? static_cast<std::uint32_t>(kScanNs * c / kColumns) : 0U;
          scan_.set_point(scan_.index(r, c), (range * d_base).cast<float>(), static_cast<float>(range), 100, t_off);
        }
      }
    }
    scan_.meta.t_ns = timed ? vehicle_.now_ns - kScanNs : vehicle_.now_ns;
    scan_.meta.complete = true;
    scan_.meta.sequence = seq_++;
    ++counters_.scans_complete;
    if (silent) {
      return saflip::hal::LidarPoll::kNothing;
    }
    out.copy_from(scan_);
    return saflip::hal::LidarPoll::kScan;
  }
  [[nodiscard]] const saflip::hal::LidarCounters& counters() const override { return counters_; }
  saflip::hal::LidarCounters& counters() { return counters_; }
  [[nodiscard]] std::uint32_t rings() const override { return kRings; }
  [[nodiscard]] std::uint32_t max_columns() const override { return kColumns; }
  bool silent = false;
  bool timed = false;
  static constexpr std::int64_t kScanNs = 100'000'000;

 private:
  static constexpr std::uint32_t kRings = 32;
  static constexpr std::uint32_t kColumns = 720;
  const IdealVehicle& vehicle_;
  saflip::hal::LidarScan scan_;
  saflip::hal::LidarCounters counters_;
  std::uint64_t seq_ = 0;
};

class SteadyImu final : public saflip::hal::ImuSource {
 public:
  std::size_t poll(std::int64_t now_ns, std::span<saflip::hal::ImuSample> out) override {
    if (silent || out.empty()) {
      return 0;
    }
    out[0] = saflip::hal::ImuSample{};
    out[0].t_ns = now_ns;
    out[0].f_flu_m_s2 = {0.0, 0.0, 9.81};
    out[0].omega_flu_rad_s = omega;
    last_ = now_ns;
    ++samples_;
    return 1;
  }
  [[nodiscard]] saflip::hal::ImuStatus status(std::int64_t /*now_ns*/) const override {
    return {saflip::hal::ImuHealth::kOk, last_, samples_, 0};
  }
  bool silent = false;
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();  // the rate every sample reports

 private:
  std::int64_t last_ = 0;
  std::uint64_t samples_ = 0;
};

}  // namespace saflip::test
