// The simulated devices speak the real wire formats: the firmware's own decoders read them back
// to what the world and the vehicle were.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "saflip/can_imu/dronecan_imu_source.hpp"
#include "saflip/lidar_source/packet_lidar_source.hpp"
#include "saflip/sim/run/memory_links.hpp"
#include "saflip/sim/run/sim_imu.hpp"
#include "saflip/sim/run/sim_lidar.hpp"
#include "saflip/sim/world/scenes.hpp"
#include "saflip/test/alloc_guard.hpp"

namespace {

using saflip::core::ViewPose;

std::unique_ptr<saflip::sim::World> plane_wall() {
  std::string error;
  auto w = saflip::sim::World::create(saflip::sim::make_plane_wall({}), error);
  EXPECT_TRUE(w) << error;
  return w;
}

TEST(SimDevices, GivenVelodyneFacingAWall_WhenPacketsDecoded_ThenRangesMatchTheWorld) {
  const auto world = plane_wall();
  saflip::sim::MemoryDatagramLink link(512, 1206, 32);
  saflip::sim::SimLidarConfig cfg;
  cfg.range_noise_m = 0.0;
  saflip::sim::SimVelodyne lidar(*world, cfg, link, 0);
  saflip::drivers::lidar_source::VelodyneSource source;
  ASSERT_TRUE(source.init({}, link));
  saflip::hal::LidarScan scan;
  ASSERT_TRUE(scan.init(source.rings(), source.max_columns()));
  const ViewPose pose{{0.0, -20.0, 10.0}, 1.5707963267948966};  // 20 m in front of the wall y = 0, facing it
  std::uint32_t scans = 0;
  for (std::int64_t t = 0; t < 350'000'000 && scans < 2; t += 20'000'000) {
    lidar.advance(t, t + 20'000'000, pose, pose);
    scans += source.poll(scan) == saflip::hal::LidarPoll::kScan ? 1U : 0U;
  }
  ASSERT_GE(scans, 2U);
  EXPECT_TRUE(scan.meta.complete);
  EXPECT_EQ(link.dropped(), 0U);
  // Every valid point, moved to map with the pose, lies on the wall (y = 0) or the ground (z = 0)
  // to the format's resolution (2 mm range, 0.01 deg azimuth: ~1 cm at 20-60 m).
  const saflip::core::Transform T = pose.to_pose().transform();
  std::size_t on_wall = 0;
  std::size_t valid = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (scan.valid()[i] == 0) {
      continue;
    }
    ++valid;
    const Eigen::Vector3d p = T * scan.xyz_m()[i].cast<double>();
    const double off = std::min(std::abs(p.y()), std::abs(p.z()));
    EXPECT_LT(off, 0.05) << p.transpose();
    on_wall += std::abs(p.y()) < 0.05 ? 1U : 0U;
  }
  EXPECT_GT(valid, 2000U);
  EXPECT_GT(on_wall, 1000U);
}

// Packets as their times and bytes.
using Packets = std::vector<std::pair<std::int64_t, std::vector<std::uint8_t>>>;

// Every packet that `fly` makes the LiDAR send.
Packets packets_of(const saflip::sim::World& world, unsigned threads,
                   void (*fly)(saflip::sim::SimVelodyne& lidar, saflip::sim::MemoryDatagramLink& link, Packets& out)) {
  saflip::sim::MemoryDatagramLink link(4096, 1206, 64);
  saflip::sim::SimLidarConfig cfg;
  cfg.cast_threads = threads;
  saflip::sim::SimVelodyne lidar(world, cfg, link, 0);
  Packets out;
  fly(lidar, link, out);
  return out;
}

void drain(saflip::sim::MemoryDatagramLink& link, Packets& out) {
  for (int n = link.receive(); n > 0; n = link.receive()) {
    for (int i = 0; i < n; ++i) {
      const saflip::hal::Datagram d = link.datagram(static_cast<std::size_t>(i));
      out.emplace_back(d.t_ns, std::vector<std::uint8_t>(d.payload.begin(), d.payload.end()));
    }
  }
}

// A climbing, turning vehicle sampled every 5 ms over 0.3 s.
ViewPose turning(std::int64_t t_ns) {
  const double t = static_cast<double>(t_ns) * 1e-9;
  return ViewPose{{4.0 * t, -20.0 + 0.5 * t, 10.0 + t}, 1.5707963267948966 + 0.6 * t};
}

TEST(SimDevices, GivenAWholeTrackAtOnce_WhenCastOnThePool_ThenTheSamePacketsAsStepByStep) {
  const auto world = plane_wall();
  const auto by_step = packets_of(*world, 1, [](auto& lidar, auto& link, auto& out) {
    for (std::int64_t t = 0; t < 300'000'000; t += 5'000'000) {
      lidar.advance(t, t + 5'000'000, turning(t), turning(t + 5'000'000));
      drain(link, out);
    }
  });
  const auto by_track = packets_of(*world, 2, [](auto& lidar, auto& link, auto& out) {
    std::vector<saflip::sim::TimedViewPose> track;
    for (std::int64_t t = 0; t <= 300'000'000; t += 5'000'000) {
      track.push_back({t, turning(t)});
      if (t % 20'000'000 == 0 && t > 0) {  // one batch per 50 Hz cycle, as the simulator does
        lidar.advance(track);
        drain(link, out);
        track.erase(track.begin(), track.end() - 1);
      }
    }
    lidar.advance(track);
    drain(link, out);
  });
  ASSERT_EQ(by_step.size(), 227U);  // one every 1.327 ms (754/s) from t = 0 to 0.3 s
  ASSERT_EQ(by_track.size(), by_step.size());
  for (std::size_t i = 0; i < by_step.size(); ++i) {
    ASSERT_EQ(by_track[i].first, by_step[i].first) << i;
    ASSERT_EQ(by_track[i].second, by_step[i].second) << i;  // byte for byte
  }
}

TEST(SimDevices, GivenFullDatagramLink_WhenSent_ThenDroppedAndCounted) {
  saflip::sim::MemoryDatagramLink link(2, 8, 4);
  const std::uint8_t bytes[4] = {1, 2, 3, 4};
  EXPECT_TRUE(link.send(bytes, 1));
  EXPECT_TRUE(link.send(bytes, 2));
  EXPECT_FALSE(link.send(bytes, 3));
  const std::uint8_t long_bytes[9] = {};
  EXPECT_FALSE(link.send(long_bytes, 4));
  EXPECT_EQ(link.dropped(), 2U);
  ASSERT_EQ(link.receive(), 2);
  EXPECT_EQ(link.datagram(1).t_ns, 2);
  EXPECT_EQ(link.datagram(0).payload.size(), 4U);
  EXPECT_EQ(link.receive(), 0);
}

TEST(SimDevices, GivenHoveringVehicle_WhenImuSamplesDecoded_ThenGravityUpInFluAndNoYawRate) {
  saflip::sim::MemoryCanBus bus(256);
  saflip::sim::SimImu imu({42, 200.0}, bus.a(), 0);
  saflip::drivers::can::dronecan::ImuSourceConfig cfg;
  cfg.imu_node_id = 42;
  saflip::drivers::can::dronecan::DroneCanImuSource source(bus.b(), cfg, 0);
  saflip::sim::VehicleState state;
  state.yaw_rad = 0.7;
  std::array<saflip::hal::ImuSample, 16> out{};
  std::size_t got = 0;
  for (std::int64_t t = 0; t <= 100'000'000; t += 20'000'000) {
    imu.advance(t, state);
    bus.b().set_time(t);
    const std::size_t n = source.poll(t, out);
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_NEAR(out[i].f_flu_m_s2.z(), 9.80665, 0.01);  // float16 on the wire
      EXPECT_NEAR(out[i].f_flu_m_s2.x(), 0.0, 0.01);
      EXPECT_NEAR(out[i].omega_flu_rad_s.norm(), 0.0, 1e-3);
    }
    got += n;
  }
  EXPECT_EQ(got, imu.samples());
  EXPECT_EQ(imu.send_failures(), 0U);
}

TEST(SimDevices, GivenAcceleratingForward_WhenImuSamplesDecoded_ThenForwardSpecificForceInBodyFrame) {
  saflip::sim::MemoryCanBus bus(256);
  saflip::sim::SimImu imu({42, 100.0}, bus.a(), 0);
  saflip::drivers::can::dronecan::ImuSourceConfig cfg;
  cfg.imu_node_id = 42;
  saflip::drivers::can::dronecan::DroneCanImuSource source(bus.b(), cfg, 0);
  saflip::sim::VehicleState state;
  state.yaw_rad = 1.5707963267948966;  // facing north
  state.a_map_mps2 = {0.0, 2.0, 0.0};  // accelerating north = forward
  state.yaw_rate_rps = 0.1;            // turning left
  imu.advance(0, state);
  std::array<saflip::hal::ImuSample, 4> out{};
  ASSERT_EQ(source.poll(0, out), 1U);
  EXPECT_NEAR(out[0].f_flu_m_s2.x(), 2.0, 0.01);
  EXPECT_NEAR(out[0].f_flu_m_s2.y(), 0.0, 0.01);
  EXPECT_NEAR(out[0].omega_flu_rad_s.z(), 0.1, 1e-3);
}

}  // namespace
