// sim serve's autopilot (sim/serve/sim_autopilot.hpp) at the link, through drivers/mavlink's
// codec: PX4's hand-over to OFFBOARD after a second of setpoints, its offboard-loss hold,
// ArduCopter's messages and GUIDED, the camera's answers, and frames it must ignore.
#include <gtest/gtest.h>

#include <vector>

#include "saflip/core/frames.hpp"
#include "saflip/sim/serve/sim_autopilot.hpp"

namespace saflip::sim {
namespace {

namespace mav = drivers::mavlink;
constexpr std::int64_t kStep = 5'000'000;

struct Link {
  std::vector<mav::Frame> out;  // what the autopilot sent
  std::vector<std::uint32_t> captures;
  std::vector<std::string> texts;
  mav::Parser parser;
  mav::FrameWriter companion{1, 191};

  SimAutopilotEvents events() {
    SimAutopilotEvents e;
    e.send = [this](std::span<const std::uint8_t> bytes) {
      mav::Frame f;
      ASSERT_EQ(parser.parse(bytes, f), mav::ParseEvent::kFrame);
      out.push_back(f);
    };
    e.capture = [this](std::int64_t /*t*/, std::uint32_t seq) { captures.push_back(seq); };
    e.text = [this](std::int64_t /*t*/, std::uint8_t /*sev*/, const std::string& s) { texts.push_back(s); };
    return e;
  }
  template <typename M>
  mav::Frame frame(const M& m, mav::FrameWriter& w) {
    mav::FrameBuffer buf{};
    const std::size_t n = w.write(m, buf);
    std::span<const std::uint8_t> in(buf.data(), n);
    mav::Frame f;
    EXPECT_EQ(parser.parse(in, f), mav::ParseEvent::kFrame);
    return f;
  }
  template <typename M>
  [[nodiscard]] std::vector<M> sent() const {
    std::vector<M> v;
    for (const mav::Frame& f : out) {
      M m;
      if (mav::decode(f, m)) {
        v.push_back(m);
      }
    }
    return v;
  }
};

VehicleParams calm() {
  VehicleParams p;
  p.noise.position_std_m = 0.0;
  p.noise.bias_std_m = 0.0;
  p.noise.yaw_std_rad = 0.0;
  return p;
}

mav::SetPositionTargetLocalNed setpoint(double east, double north, double up, double yaw_enu) {
  mav::SetPositionTargetLocalNed sp;
  sp.target_system = 1;
  sp.target_component = 1;
  sp.type_mask = mav::kTypeMaskPositionYaw;
  sp.x = static_cast<float>(north);
  sp.y = static_cast<float>(east);
  sp.z = static_cast<float>(-up);
  sp.yaw = static_cast<float>(core::yaw_enu_to_ned(yaw_enu));
  return sp;
}

TEST(SimAutopilot, GivenPx4WhenSetpointsStreamOverOneSecondThenOffboardAndTheVehicleFollows) {
  Link link;
  Multirotor vehicle(calm(), core::ViewPose{{0, 0, 10}, 0.0}, 0);
  SimAutopilot ap({}, vehicle, link.events());
  std::int64_t t = 0;
  for (int i = 0; i < 200; ++i) {  // 1 s without setpoints: POSCTL, pose and heartbeats flow
    vehicle.step(kStep);
    t += kStep;
    ap.tick(t);
  }
  EXPECT_FALSE(ap.companion_in_control());
  EXPECT_STREQ(ap.mode_name(), "POSCTL");
  const auto odometry = link.sent<mav::Odometry>();
  EXPECT_NEAR(static_cast<double>(odometry.size()), 50.0, 2.0);
  EXPECT_EQ(odometry.back().frame_id, mav::kMavFrameLocalNed);
  EXPECT_EQ(odometry.back().child_frame_id, mav::kMavFrameBodyFrd);
  EXPECT_NEAR(odometry.back().z, -10.0F, 0.05F);  // NED: 10 m up
  const auto hb = link.sent<mav::Heartbeat>();
  ASSERT_FALSE(hb.empty());
  EXPECT_EQ(hb.back().autopilot, mav::kMavAutopilotPx4);
  EXPECT_EQ(hb.back().custom_mode, 3U << 16U);
  EXPECT_NE(hb.back().base_mode & mav::kMavModeFlagSafetyArmed, 0);

  const mav::Frame sp = link.frame(setpoint(5.0, 0.0, 10.0, 0.5), link.companion);
  for (int i = 0; i < 240 && !ap.companion_in_control(); ++i) {  // 20 Hz stream
    if (i % 10 == 0) {
      ap.handle(sp, t);
    }
    vehicle.step(kStep);
    t += kStep;
    ap.tick(t);
  }
  ASSERT_TRUE(ap.companion_in_control());
  EXPECT_GT(t, 1'000'000'000 + 1'000'000'000 - 60'000'000);  // not before a second of stream
  EXPECT_EQ(link.sent<mav::Heartbeat>().back().custom_mode, 6U << 16U);
  ap.handle(sp, t);
  EXPECT_NEAR(vehicle.reference().p_map_m.x(), 5.0, 1e-5);  // ENU east from NED y
  EXPECT_NEAR(vehicle.reference().yaw_rad, 0.5, 1e-5);

  // Setpoints stop: after COM_OF_LOSS_T PX4 holds where it is.
  for (int i = 0; i < 250; ++i) {
    vehicle.step(kStep);
    t += kStep;
    ap.tick(t);
  }
  EXPECT_FALSE(ap.companion_in_control());
  EXPECT_STREQ(ap.mode_name(), "AUTO_LOITER");
  EXPECT_EQ(ap.counters().offboard_losses, 1U);
  EXPECT_EQ(link.sent<mav::Heartbeat>().back().custom_mode, (4U << 16U) | (3U << 24U));
  const Eigen::Vector3d held = vehicle.reference().p_map_m;
  ap.handle(link.frame(setpoint(40.0, 0.0, 10.0, 0.0), link.companion), t);
  EXPECT_TRUE(vehicle.reference().p_map_m.isApprox(held)) << "setpoints are ignored outside OFFBOARD";
}

TEST(SimAutopilot, GivenAnImageCommandThenTheCameraAcksAndTriggersWithTheSequence) {
  Link link;
  Multirotor vehicle(calm(), core::ViewPose{{0, 0, 10}, 0.0}, 0);
  SimAutopilot ap({}, vehicle, link.events());
  ap.tick(kStep);
  mav::CommandLong c;
  c.command = mav::kMavCmdImageStartCapture;
  c.target_system = 1;
  c.target_component = mav::kMavCompIdCamera;
  c.param[2] = 1.0F;
  c.param[3] = 7.0F;
  link.out.clear();
  ap.handle(link.frame(c, link.companion), 2 * kStep);
  ASSERT_EQ(link.out.size(), 2U);
  EXPECT_EQ(link.out[0].compid, mav::kMavCompIdCamera);
  mav::CommandAck ack;
  ASSERT_TRUE(mav::decode(link.out[0], ack));
  EXPECT_EQ(ack.command, mav::kMavCmdImageStartCapture);
  EXPECT_EQ(ack.result, 0);
  EXPECT_EQ(ack.target_component, 191);
  mav::CameraTriggerMsg trig;
  ASSERT_TRUE(mav::decode(link.out[1], trig));
  EXPECT_EQ(trig.seq, 7U);
  EXPECT_EQ(link.captures, std::vector<std::uint32_t>{7});
  // Another command: unsupported, and no image.
  c.command = 400;
  c.target_component = 1;
  ap.handle(link.frame(c, link.companion), 3 * kStep);
  ASSERT_TRUE(mav::decode(link.out.back(), ack));
  EXPECT_EQ(ack.result, 3);
  EXPECT_EQ(link.captures.size(), 1U);
}

TEST(SimAutopilot, GivenArduPilotThenLocalPositionAndAttitudeAndGuidedWithoutLossTimeout) {
  Link link;
  Multirotor vehicle(calm(), core::ViewPose{{3, 4, 10}, 1.0}, 0);
  SimAutopilotConfig cfg;
  cfg.kind = AutopilotKind::kArduPilot;
  SimAutopilot ap(cfg, vehicle, link.events());
  const mav::Frame sp = link.frame(setpoint(3.0, 4.0, 12.0, 1.0), link.companion);
  std::int64_t t = 0;
  for (int i = 0; i < 300; ++i) {
    if (i % 10 == 0) {
      ap.handle(sp, t);
    }
    vehicle.step(kStep);
    t += kStep;
    ap.tick(t);
  }
  EXPECT_TRUE(ap.companion_in_control());
  EXPECT_STREQ(ap.mode_name(), "GUIDED");
  EXPECT_TRUE(link.sent<mav::Odometry>().empty());
  const auto lp = link.sent<mav::LocalPositionNed>();
  const auto aq = link.sent<mav::AttitudeQuaternion>();
  ASSERT_FALSE(lp.empty());
  ASSERT_EQ(lp.size(), aq.size());
  EXPECT_EQ(lp.back().time_boot_ms, aq.back().time_boot_ms);
  EXPECT_NEAR(lp.back().x, 4.0F, 0.1F);  // north
  const auto& q = aq.back();
  const double yaw = core::yaw_of(core::q_ned_frd_to_q_enu_flu(core::quat_from_mavlink({q.q1, q.q2, q.q3, q.q4})));
  EXPECT_NEAR(yaw, 1.0, 0.02);
  const auto hb = link.sent<mav::Heartbeat>();
  EXPECT_EQ(hb.back().autopilot, mav::kMavAutopilotArduPilotMega);
  EXPECT_EQ(hb.back().custom_mode, 4U);
  for (int i = 0; i < 600; ++i) {  // no setpoints for 3 s: GUIDED keeps its position target
    vehicle.step(kStep);
    t += kStep;
    ap.tick(t);
  }
  EXPECT_TRUE(ap.companion_in_control());
  EXPECT_NEAR(vehicle.state().p_map_m.z(), 12.0, 0.3);
  ap.take_control_back(t);
  EXPECT_EQ(link.sent<mav::Heartbeat>().back().custom_mode, 5U);  // LOITER
}

TEST(SimAutopilot, GivenFramesOfAnotherSystemOrUnusableSetpointsThenCountedAndIgnored) {
  Link link;
  Multirotor vehicle(calm(), core::ViewPose{{0, 0, 10}, 0.0}, 0);
  SimAutopilot ap({}, vehicle, link.events());
  mav::FrameWriter stranger(7, 191);
  ap.handle(link.frame(setpoint(9.0, 9.0, 9.0, 0.0), stranger), kStep);
  EXPECT_EQ(ap.counters().foreign_frames, 1U);
  mav::SetPositionTargetLocalNed velocity_only = setpoint(1.0, 1.0, 1.0, 0.0);
  velocity_only.type_mask = 0x0DC7;  // position ignored
  ap.handle(link.frame(velocity_only, link.companion), kStep);
  EXPECT_EQ(ap.counters().setpoints_ignored, 1U);
  EXPECT_EQ(ap.counters().setpoints, 0U);
  mav::StatusText st;
  const std::string text = "saflip: DONE: returned to start";
  std::copy(text.begin(), text.end(), st.text.begin());
  ap.handle(link.frame(st, link.companion), kStep);
  EXPECT_EQ(link.texts, std::vector<std::string>{text});
}

}  // namespace
}  // namespace saflip::sim
