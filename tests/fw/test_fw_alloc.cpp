// saflip-fw's cycle with the real drivers on loopback (issue 10, "Done when"): the UDP LiDAR
// (UdpReceiver + VelodyneSource) and the MAVLink link (UdpTransport + MavlinkAutopilot behind the
// firmware's MavlinkDriver) under FlightApp + FlightCycle, paced by MonotonicClock at 50 Hz. A
// test peer streams VLP-16 packets of a wall and plays PX4 in OFFBOARD, its vehicle flying to
// each setpoint at 5 m/s; after warm-up, 200 cycles with scans arriving, plans, captures and setpoints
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
#include "udp_peer.hpp"
#include "wall_vlp16.hpp"

namespace {

namespace ml = saflip::drivers::mavlink_link;
namespace mv = saflip::drivers::mavlink;
namespace vel = saflip::drivers::velodyne;

constexpr double kWallX = 25.0;

// The packets a VLP-16 sends in one 20 ms cycle, of the wall, from the vehicle's pose.
class WallSensor {
 public:
  void send_cycle(saflip::test::mavlink::UdpPeer& peer, std::uint16_t port, const saflip::core::ViewPose& pose) {
    owed_us_ += 20'000.0;
    while (owed_us_ >= wall_.packet_period_us()) {
      owed_us_ -= wall_.packet_period_us();
      const std::span<const std::uint8_t> p = wall_.next(pose.p_map_m.x(), pose.yaw_rad);
      peer.send_bytes(port, p.data(), p.size());
    }
  }

 private:
  saflip::test::WallVlp16 wall_{kWallX};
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
      // The vehicle flies toward the setpoint at 5 m/s and 100 deg/s.
      const Eigen::Vector3d d = sp.p_map_m - vehicle.p_map_m;
      vehicle.p_map_m += d.norm() > 0.1 ? Eigen::Vector3d(d.normalized() * 0.1) : d;
      const double dyaw = saflip::core::wrap_pi(sp.yaw_rad - vehicle.yaw_rad);
      vehicle.yaw_rad += std::clamp(dyaw, -0.035, 0.035);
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
