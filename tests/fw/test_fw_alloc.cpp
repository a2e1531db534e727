// saflip-fw's cycle with the real drivers on loopback (issue 10, "Done when"): the UDP LiDAR
// (UdpReceiver + VelodyneSource) and the MAVLink link (UdpTransport + MavlinkAutopilot behind the
// firmware's MavlinkDriver) under FlightApp + FlightCycle, paced by MonotonicClock at 50 Hz. A
// test peer streams VLP-16 packets of a wall and plays PX4 in OFFBOARD, its vehicle landing on
// each setpoint; after warm-up, 200 cycles with scans arriving, plans, captures and setpoints
// going out make no heap allocation and no page fault.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "mavlink_driver.hpp"
#include "saflip/lidar_source/packet_lidar_source.hpp"
#include "saflip/linux/monotonic_clock.hpp"
#include "saflip/mavlink/messages.hpp"
#include "saflip/mavlink_link/udp_transport.hpp"
#include "saflip/net/udp_receiver.hpp"
#include "saflip/rt/flight_app.hpp"
#include "saflip/test/alloc_guard.hpp"
#include "saflip/velodyne/velodyne_encoder.hpp"
#include "udp_peer.hpp"

namespace {

namespace ml = saflip::drivers::mavlink_link;
namespace mv = saflip::drivers::mavlink;
namespace vel = saflip::drivers::velodyne;

constexpr double kWallX = 25.0;

// VLP-16 packets of the wall x = kWallX (map) seen from a pose; no allocation per packet.
class WallSensor {
 public:
  WallSensor() {
    ring_deg_ = vel::model_info(vel::Model::kVlp16).vertical_deg;
    std::sort(ring_deg_.begin(), ring_deg_.end());
  }
  // The packets due in one 20 ms cycle, sent to `port`.
  void send_cycle(saflip::test::mavlink::UdpPeer& peer, std::uint16_t port, const saflip::core::ViewPose& pose) {
    const double step_cdeg = vel::azimuth_step_per_packet_cdeg(enc_);
    const double period_us = vel::packet_period_us(enc_.mode);
    owed_us_ += 20'000.0;
    while (owed_us_ >= period_us) {
      owed_us_ -= period_us;
      for (std::uint32_t c = 0; c < 24; ++c) {
        const double az = (azimuth_cdeg_ + step_cdeg * c / 24.0) * 0.01 * std::numbers::pi / 180.0;
        for (std::size_t r = 0; r < vel::kLasers; ++r) {
          const double w = ring_deg_[r] * std::numbers::pi / 180.0;
          const double dx = std::cos(w) * std::cos(az);
          const double dy = -std::cos(w) * std::sin(az);
          const double mx = std::cos(pose.yaw_rad) * dx - std::sin(pose.yaw_rad) * dy;
          const double range = mx > 1e-6 ? (kWallX - pose.p_map_m.x()) / mx : 0.0;
          ranges_[c * vel::kLasers + r] = range > 0.5 && range < 120.0 ? static_cast<float>(range) : 0.0F;
          intensity_[c * vel::kLasers + r] = 100;
        }
      }
      vel::encode_ranges(enc_, static_cast<std::uint32_t>(t_us_), azimuth_cdeg_, ranges_, intensity_, {}, {}, packet_);
      peer.send_bytes(port, packet_.data(), packet_.size());
      azimuth_cdeg_ = std::fmod(azimuth_cdeg_ + step_cdeg, 36000.0);
      t_us_ = std::fmod(t_us_ + period_us, 3.6e9);
    }
  }

 private:
  vel::EncoderConfig enc_{};
  std::array<float, vel::kLasers> ring_deg_{};
  std::array<float, 24 * vel::kLasers> ranges_{};
  std::array<std::uint8_t, 24 * vel::kLasers> intensity_{};
  std::array<std::uint8_t, vel::kPacketBytes> packet_{};
  double azimuth_cdeg_ = 0.0;
  double t_us_ = 1e6;
  double owed_us_ = 0.0;
};

mv::Heartbeat px4_offboard() {
  mv::Heartbeat hb;
  hb.type = mv::kMavTypeQuadrotor;
  hb.autopilot = mv::kMavAutopilotPx4;
  hb.base_mode = 157;          // armed, custom mode
  hb.custom_mode = 6U << 16U;  // OFFBOARD
  hb.system_status = 4;
  return hb;
}

// PX4's ODOMETRY of a vehicle at `p` (map, ENU): NED position, FRD->NED yaw quaternion.
mv::Odometry odometry_at(const saflip::core::ViewPose& p, std::uint64_t t_us) {
  mv::Odometry o;
  o.time_usec = t_us;
  o.x = static_cast<float>(p.p_map_m.y());
  o.y = static_cast<float>(p.p_map_m.x());
  o.z = static_cast<float>(-p.p_map_m.z());
  const double yaw_ned = std::numbers::pi / 2.0 - p.yaw_rad;
  o.q = {static_cast<float>(std::cos(yaw_ned / 2.0)), 0.0F, 0.0F, static_cast<float>(std::sin(yaw_ned / 2.0))};
  o.pose_covariance[0] = std::nanf("");
  o.velocity_covariance[0] = std::nanf("");
  o.quality = 100;
  return o;
}

TEST(FirmwareLoop, GivenRealUdpLidarAndMavlinkOnLoopback_WhenCyclesRun_ThenNoAllocationNoPageFault) {
  saflip::drivers::net::UdpReceiver lidar_rx;
  std::string err;
  saflip::drivers::net::UdpConfig ucfg;
  ucfg.bind_address = "127.0.0.1";
  ASSERT_TRUE(lidar_rx.open(ucfg, err)) << err;
  auto lidar = std::make_unique<saflip::drivers::lidar_source::VelodyneSource>();
  ASSERT_TRUE(lidar->init(vel::ScanConfig{}, lidar_rx));

  ml::UdpTransport transport;
  ml::UdpTransportConfig tcfg;
  tcfg.bind_address = "127.0.0.1";
  tcfg.local_port = 0;
  ASSERT_TRUE(transport.open(tcfg, err)) << err;
  auto link = std::make_unique<ml::MavlinkAutopilot>(ml::MavlinkAutopilotConfig{}, transport);
  auto link_events = std::make_unique<saflip::fw::LinkEventRing>();
  saflip::fw::MavlinkDriver driver(*link, *link_events);

  struct NoImu final : saflip::hal::ImuSource {
    std::size_t poll(std::int64_t /*now_ns*/, std::span<saflip::hal::ImuSample> /*out*/) override { return 0; }
    [[nodiscard]] saflip::hal::ImuStatus status(std::int64_t /*now_ns*/) const override { return {}; }
  } imu;
  auto telemetry = std::make_unique<saflip::rt::TelemetryRing>();
  auto events = std::make_unique<saflip::rt::EventRing>();
  auto captures = std::make_unique<saflip::rt::CaptureRing>();
  auto cycle = std::make_unique<saflip::rt::FlightCycle>();
  saflip::core::MissionRoute route;
  route.add({kWallX, 0.0, 10.0});
  route.add({kWallX, 200.0, 10.0});
  saflip::rt::CycleConfig cc;
  cc.imu_required = false;
  ASSERT_TRUE(cycle->init(cc, saflip::core::PlannerParams{}, route,
                          {lidar.get(), &imu, link.get(), link.get(), telemetry.get(), events.get()}));
  auto app = std::make_unique<saflip::rt::FlightApp>();
  ASSERT_TRUE(app->init({}, {cycle.get(), link.get(), link.get(), link.get(), &driver, captures.get(), nullptr}));

  saflip::test::mavlink::UdpPeer px4;
  saflip::test::mavlink::UdpPeer sensor;
  ASSERT_TRUE(px4.ok() && sensor.ok());
  WallSensor wall;
  saflip::drivers::linux::MonotonicClock clock;
  saflip::core::ViewPose vehicle{{0.0, 0.0, 10.0}, 0.0};
  std::int64_t t = clock.now_ns();
  std::uint64_t k = 0;
  // One period: the peer's traffic, then the firmware's cycle. Nothing here allocates.
  const auto period = [&] {
    if (k % 50 == 0) {
      px4.send(transport.local_port(), px4_offboard());
    }
    saflip::core::ViewPose sp;
    if (app->in_control() && link->current_setpoint(sp)) {
      vehicle = sp;  // an ideal vehicle: it is where it was told to be
    }
    px4.send(transport.local_port(), odometry_at(vehicle, k * 20'000));
    wall.send_cycle(sensor, lidar_rx.local_port(), vehicle);
    t += 20'000'000;
    clock.sleep_until_ns(t);
    app->run_cycle(clock.now_ns());
    saflip::rt::TelemetryFrame f;
    while (telemetry->try_pop(f)) {
    }
    saflip::core::MissionEvent e;
    while (events->try_pop(e)) {
    }
    saflip::rt::CaptureEntry c;
    while (captures->try_pop(c)) {
    }
    ml::LinkEvent le;
    while (link_events->try_pop(le)) {
    }
    px4.discard();
    ++k;
  };
  for (int i = 0; i < 150; ++i) {  // 3 s: the peer learned, the first scans, plans and captures
    period();
  }
  ASSERT_TRUE(app->in_control());
  const std::uint64_t scans0 = cycle->health().lidar_scans;
  const std::uint64_t setpoints0 = link->counters().setpoints_sent;
  const std::uint64_t captures0 = app->counters().captures;
  saflip::test::AllocGuard guard;
  for (int i = 0; i < 200; ++i) {
    period();
  }
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(guard.stop()));
  // Work really happened inside the guard: scans in (10 Hz), setpoints out (20 Hz), images.
  EXPECT_GE(cycle->health().lidar_scans - scans0, 30U);
  EXPECT_GE(link->counters().setpoints_sent - setpoints0, 60U);
  EXPECT_GE(app->counters().captures - captures0, 1U);
  EXPECT_NE(cycle->state(), saflip::core::MissionState::kIdle);
  EXPECT_NE(cycle->state(), saflip::core::MissionState::kAbort);
}

}  // namespace
