// Scan deskew measured where the truth is known (issue 11, section 3): a vehicle turning at
// 30 deg/s while flying at 4 m/s past a wall (closing on it at 20 deg, so the translation counts
// too: motion along a plane is invisible in a distance to it). The simulated VLP-16 ray-casts each
// packet from the true pose at its time, the simulated DroneCAN IMU reports the true rate, and
// both reach the deskewer through the firmware's own decoders, as in the flight cycle. Each
// completed scan is placed with the true pose at the cycle that polled it (the pose the cycle
// places a scan with) and scored by the RMS distance of its points to the true surface, as it
// came and deskewed to that pose's time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

#include "saflip/can_imu/dronecan_imu_source.hpp"
#include "saflip/core/scan_deskew.hpp"
#include "saflip/lidar_source/packet_lidar_source.hpp"
#include "saflip/sim/run/memory_links.hpp"
#include "saflip/sim/run/sim_imu.hpp"
#include "saflip/sim/run/sim_lidar.hpp"
#include "saflip/sim/world/scenes.hpp"

namespace {

using saflip::core::ViewPose;

constexpr double kTurnRadS = 30.0 * std::numbers::pi / 180.0;
constexpr double kSpeedMS = 4.0;
constexpr double kClosingRad = 20.0 * std::numbers::pi / 180.0;
constexpr std::int64_t kStepNs = 5'000'000;    // vehicle and IMU: 200 Hz
constexpr std::int64_t kCycleNs = 20'000'000;  // the flight software: 50 Hz

// Truth: the wall y = 0 (facing -y) 20 m ahead-left; the vehicle flies +x, closing at 20 deg,
// yawing left at 30 deg/s from 75 deg (facing the wall at mid-flight).
ViewPose true_pose(std::int64_t t_ns) {
  const double t_s = static_cast<double>(t_ns) * 1e-9;
  const Eigen::Vector3d v(kSpeedMS * std::cos(kClosingRad), kSpeedMS * std::sin(kClosingRad), 0.0);
  return {Eigen::Vector3d(-4.0, -22.0, 10.0) + v * t_s, 75.0 * std::numbers::pi / 180.0 + kTurnRadS * t_s};
}

struct Rms {
  double sum_sq_m2 = 0.0;
  std::size_t n = 0;
  [[nodiscard]] double value() const { return n == 0 ? 0.0 : std::sqrt(sum_sq_m2 / static_cast<double>(n)); }
};

void score(const saflip::sim::World& world, const saflip::hal::LidarScan& scan,
           const saflip::core::Transform& T_map_sensor, Rms& out) {
  for (std::size_t i = 0; i < scan.size(); i += 3) {  // a third of the points: same figure, a third of the queries
    if (scan.valid()[i] == 0) {
      continue;
    }
    const Eigen::Vector3d p_map = T_map_sensor * scan.xyz_m()[i].cast<double>();
    saflip::sim::SurfacePoint sp;
    const double d = world.nearest(p_map, 20.0, sp) ? sp.distance_m : 20.0;
    out.sum_sq_m2 += d * d;
    ++out.n;
  }
}

TEST(SimDeskew, GivenTurning30DegPerSecondAt4MPerSecondPastAWall_WhenDeskewed_ThenRmsToTheTrueSurfaceFallsFivefold) {
  std::string error;
  const auto world = saflip::sim::World::create(saflip::sim::make_plane_wall({}), error);
  ASSERT_TRUE(world) << error;

  saflip::core::Transform T_base_sensor = saflip::core::Transform::Identity();  // plane_wall.yaml's mount
  T_base_sensor.linear() =
      Eigen::AngleAxisd(10.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T_base_sensor.translation() = Eigen::Vector3d(0.1, 0.0, -0.1);

  saflip::sim::MemoryDatagramLink link(512, saflip::drivers::velodyne::kPacketBytes, 32);
  saflip::sim::SimLidarConfig lidar_cfg;
  lidar_cfg.T_base_sensor = T_base_sensor;
  lidar_cfg.range_noise_m = 0.0;  // the figure is the skew, not the sensor's noise
  lidar_cfg.cast_threads = 1;
  saflip::sim::SimVelodyne lidar(*world, lidar_cfg, link, 0);
  saflip::drivers::lidar_source::VelodyneSource lidar_source;
  ASSERT_TRUE(lidar_source.init({}, link));

  saflip::sim::MemoryCanBus bus(1024);
  saflip::sim::SimImu imu({42, 200.0}, bus.a(), 0);
  saflip::drivers::can::dronecan::ImuSourceConfig imu_cfg;
  imu_cfg.imu_node_id = 42;
  saflip::drivers::can::dronecan::DroneCanImuSource imu_source(bus.b(), imu_cfg, 0);

  saflip::core::ScanDeskew deskew;
  ASSERT_TRUE(deskew.init({}, T_base_sensor));
  saflip::hal::LidarScan scan;
  saflip::hal::LidarScan deskewed;
  ASSERT_TRUE(scan.init(lidar_source.rings(), lidar_source.max_columns()));
  ASSERT_TRUE(deskewed.init(lidar_source.rings(), lidar_source.max_columns()));
  std::array<saflip::hal::ImuSample, 32> samples{};

  std::vector<saflip::sim::TimedViewPose> track{{0, true_pose(0)}};
  Rms raw;
  Rms fixed;
  int scored = 0;
  for (std::int64_t t = kStepNs; t <= 700'000'000; t += kStepNs) {
    track.push_back({t, true_pose(t)});
    saflip::sim::VehicleState state;
    state.yaw_rad = true_pose(t).yaw_rad;
    state.yaw_rate_rps = kTurnRadS;
    bus.b().set_time(t);
    imu.advance(t, state);
    if (t % kCycleNs != 0) {
      continue;
    }
    // A flight-software cycle at t: the packets since the last one exist, then it reads.
    lidar.advance(track);
    track.erase(track.begin(), track.end() - 1);
    const std::size_t n = imu_source.poll(t, samples);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_TRUE(deskew.add_rate(samples[i].t_ns, samples[i].omega_flu_rad_s));
    }
    if (lidar_source.poll(scan) != saflip::hal::LidarPoll::kScan || !scan.meta.complete) {
      continue;  // the first scan starts mid-revolution
    }
    const ViewPose pose = true_pose(t);
    const saflip::core::Transform T_map_sensor = pose.to_pose().transform() * T_base_sensor;
    ASSERT_TRUE(deskewed.copy_from(scan));
    const saflip::hal::LidarScan::RawPoints pts = deskewed.raw_points();
    const saflip::core::DeskewMotion motion{
        t, pose.to_pose().q_map_base,
        Eigen::Vector3d(kSpeedMS * std::cos(kClosingRad), kSpeedMS * std::sin(kClosingRad), 0.0)};
    ASSERT_EQ(deskew.deskew(
                  {std::span(pts.xyz_m, deskewed.size()), deskewed.t_offset_ns(), deskewed.valid(), deskewed.meta.t_ns},
                  motion),
              saflip::core::DeskewResult::kDeskewed);
    score(*world, scan, T_map_sensor, raw);
    score(*world, deskewed, T_map_sensor, fixed);
    ++scored;
  }
  ASSERT_GE(scored, 4);
  ASSERT_GT(raw.n, 20'000U);
  std::printf(
      "deskew: %d scans, %zu points: RMS distance to the true surface %.3f m as scanned, %.4f m deskewed (%.0fx)\n",
      scored, raw.n, raw.value(), fixed.value(), raw.value() / fixed.value());
  EXPECT_GT(raw.value(), 0.1);  // the skew is there to remove
  EXPECT_GE(raw.value(), 5.0 * fixed.value());
  EXPECT_EQ(deskew.counters().rates_out_of_order, 0U);
}

}  // namespace
