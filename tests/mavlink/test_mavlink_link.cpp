// MavlinkAutopilot over its real transports: loopback UDP sockets (a test peer plays PX4,
// ArduPilot, the camera or a stranger) and a pty for the serial line. Frames flow both ways;
// poll / service / pop_event allocate nothing.
#include <fcntl.h>
#include <pty.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <ctime>
#include <numbers>
#include <string>
#include <vector>

#include "saflip/mavlink_link/mavlink_autopilot.hpp"
#include "saflip/mavlink_link/serial_transport.hpp"
#include "saflip/mavlink_link/udp_transport.hpp"
#include "saflip/test/alloc_guard.hpp"
#include "udp_peer.hpp"

namespace mv = saflip::drivers::mavlink;
namespace ml = saflip::drivers::mavlink_link;
using saflip::hal::AutopilotKind;
using saflip::test::mavlink::UdpPeer;

namespace {

constexpr double kPi = std::numbers::pi;

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

mv::Heartbeat px4_heartbeat(std::uint8_t main_mode = 6, bool armed = true) {
  mv::Heartbeat hb;
  hb.type = mv::kMavTypeQuadrotor;
  hb.autopilot = mv::kMavAutopilotPx4;
  hb.base_mode = armed ? 157 : 29;
  hb.custom_mode = static_cast<std::uint32_t>(main_mode) << 16U;
  hb.system_status = 4;
  return hb;
}

mv::Heartbeat ardupilot_heartbeat(std::uint32_t mode = 4) {
  mv::Heartbeat hb;
  hb.type = mv::kMavTypeQuadrotor;
  hb.autopilot = mv::kMavAutopilotArduPilotMega;
  hb.base_mode = 217;
  hb.custom_mode = mode;
  hb.system_status = 4;
  return hb;
}

// ODOMETRY as PX4 sends it (the golden case's values): NED (12.5, -3.25, -8), heading 45 deg.
mv::Odometry px4_odometry(float x = 12.5F, std::uint8_t reset_counter = 2) {
  mv::Odometry o;
  o.time_usec = 123456789012ULL;
  o.x = x;
  o.y = -3.25F;
  o.z = -8.0F;
  o.q = {0.9238795F, 0.0F, 0.0F, 0.3826834F};
  o.vx = 1.5F;
  o.vy = -0.5F;
  o.vz = 0.25F;
  o.pose_covariance[0] = std::nanf("");
  o.velocity_covariance[0] = std::nanf("");
  o.reset_counter = reset_counter;
  o.estimator_type = 6;
  o.quality = 87;
  return o;
}

ml::UdpTransportConfig loopback(const std::string& peer = "", std::uint16_t peer_port = 0) {
  ml::UdpTransportConfig c;
  c.bind_address = "127.0.0.1";
  c.local_port = 0;
  c.peer_address = peer;
  c.peer_port = peer_port;
  return c;
}

// Polls until `done` holds (frames on loopback are queued by the time sendto returns; the bound
// only keeps a broken build from spinning forever).
template <typename Done>
bool poll_until(ml::MavlinkAutopilot& ap, Done done) {
  for (int i = 0; i < 200; ++i) {
    ap.poll(mono_ns());
    if (done()) {
      return true;
    }
    timespec ts{0, 1'000'000};
    nanosleep(&ts, nullptr);
  }
  return false;
}

std::vector<ml::LinkEvent> events(ml::MavlinkAutopilot& ap) {
  std::vector<ml::LinkEvent> out;
  ml::LinkEvent e;
  while (ap.pop_event(e)) {
    out.push_back(e);
  }
  return out;
}

template <typename M>
std::vector<M> messages(const std::vector<mv::Frame>& frames) {
  std::vector<M> out;
  for (const mv::Frame& f : frames) {
    M m;
    if (mv::decode(f, m)) {
      out.push_back(m);
    }
  }
  return out;
}

class MavlinkLink : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string err;
    ASSERT_TRUE(transport_.open(loopback(), err)) << err;
    ASSERT_TRUE(px4_.ok());
    ap_ = std::make_unique<ml::MavlinkAutopilot>(cfg_, transport_);
  }
  // The autopilot says hello; the link learns its address.
  void hello(const mv::Heartbeat& hb) {
    ASSERT_TRUE(px4_.send(transport_.local_port(), hb));
    ASSERT_TRUE(poll_until(*ap_, [this] { return ap_->status().heard; }));
  }
  std::vector<mv::Frame> received(int wait_ms = 200) {
    std::vector<mv::Frame> frames;
    px4_.receive(frames, wait_ms);
    return frames;
  }

  ml::MavlinkAutopilotConfig cfg_{};
  ml::UdpTransport transport_;
  UdpPeer px4_{1, 1};
  std::unique_ptr<ml::MavlinkAutopilot> ap_;
};

}  // namespace

TEST_F(MavlinkLink, GivenNoAutopilotYet_WhenServiced_ThenNothingCanBeSentAndThatIsCounted) {
  ap_->service(mono_ns(), {});
  const ml::LinkCounters& c = ap_->counters();
  EXPECT_EQ(c.transport.tx_no_peer, 1U);  // the heartbeat had nowhere to go
  EXPECT_EQ(c.send_failed, 1U);
  EXPECT_EQ(c.setpoints_no_pose, 1U);  // no reference and no pose to hold
  EXPECT_EQ(c.heartbeats_sent, 0U);
}

TEST_F(MavlinkLink, GivenAPx4HeartbeatInOffboard_WhenPolled_ThenThePeerIsLearnedAndTheStatusSaysArmedInControl) {
  hello(px4_heartbeat());
  const saflip::hal::AutopilotStatus s = ap_->status();
  EXPECT_TRUE(s.heard);
  EXPECT_EQ(s.kind, AutopilotKind::kPx4);
  EXPECT_TRUE(s.armed);
  EXPECT_TRUE(s.companion_mode);
  EXPECT_EQ(s.custom_mode, 393216U);
  EXPECT_EQ(s.system_status, 4U);
  EXPECT_GT(s.last_heartbeat_t_ns, 0);
  EXPECT_LE(s.last_heartbeat_t_ns, mono_ns());
  EXPECT_TRUE(transport_.has_peer());
  EXPECT_EQ(transport_.peer_port(), px4_.port());
  const auto ev = events(*ap_);
  ASSERT_EQ(ev.size(), 3U);
  EXPECT_EQ(ev[0].kind, ml::LinkEventKind::kPeerLearned);
  EXPECT_EQ(ev[0].port, px4_.port());
  EXPECT_EQ(ev[0].ip, 0x7F000001U);
  EXPECT_EQ(ev[1].kind, ml::LinkEventKind::kAutopilotFound);
  EXPECT_EQ(ev[1].autopilot_kind, AutopilotKind::kPx4);
  EXPECT_EQ(ev[2].kind, ml::LinkEventKind::kModeChanged);
  EXPECT_TRUE(ev[2].companion_mode);
}

TEST_F(MavlinkLink, GivenPx4LeavesOffboardOrDisarms_WhenPolled_ThenTheCompanionLosesControlWithAnEvent) {
  hello(px4_heartbeat());
  events(*ap_);
  ASSERT_TRUE(px4_.send(transport_.local_port(), px4_heartbeat(3)));  // POSCTL
  ASSERT_TRUE(poll_until(*ap_, [this] { return !ap_->status().companion_mode; }));
  EXPECT_TRUE(ap_->status().armed);
  ASSERT_TRUE(px4_.send(transport_.local_port(), px4_heartbeat(6, false)));
  ASSERT_TRUE(poll_until(*ap_, [this] { return !ap_->status().armed; }));
  EXPECT_TRUE(ap_->status().companion_mode);  // OFFBOARD again, but disarmed
  const auto ev = events(*ap_);
  ASSERT_EQ(ev.size(), 2U);
  EXPECT_EQ(ev[0].kind, ml::LinkEventKind::kModeChanged);
  EXPECT_EQ(ev[0].custom_mode, 3U << 16U);
  EXPECT_FALSE(ev[1].armed);
}

TEST_F(MavlinkLink, GivenPx4Odometry_WhenPolled_ThenThePoseIsInEnuFluWithArrivalTime) {
  hello(px4_heartbeat());
  const std::int64_t before = mono_ns();
  ASSERT_TRUE(px4_.send(transport_.local_port(), px4_odometry()));
  saflip::hal::PoseEstimate e;
  ASSERT_TRUE(poll_until(*ap_, [&] { return ap_->latest(e); }));
  EXPECT_TRUE(e.valid);
  EXPECT_GE(e.t_ns, before);  // arrival stamping on CLOCK_MONOTONIC, not the autopilot's time_usec
  EXPECT_LE(e.t_ns, mono_ns());
  EXPECT_NEAR(e.pose.p_map_m.x(), -3.25, 1e-6);    // east = NED y
  EXPECT_NEAR(e.pose.p_map_m.y(), 12.5, 1e-6);     // north = NED x
  EXPECT_NEAR(e.pose.p_map_m.z(), 8.0, 1e-6);      // up = -down
  EXPECT_NEAR(e.pose.yaw_rad(), kPi / 4.0, 1e-6);  // 45 deg east of north = 45 deg north of east
  // Body FRD (1.5, -0.5, 0.25) at heading 45 deg: NED (1.414, 0.707, 0.25), ENU (0.707, 1.414, -0.25).
  EXPECT_NEAR(e.v_map_m_s.x(), 0.7071068, 1e-5);
  EXPECT_NEAR(e.v_map_m_s.y(), 1.4142136, 1e-5);
  EXPECT_NEAR(e.v_map_m_s.z(), -0.25, 1e-6);
  EXPECT_EQ(e.reset_epoch, 0U);
}

TEST_F(MavlinkLink, GivenOdometryInAnotherFrameOrInvalid_WhenPolled_ThenItIsCountedAndNotUsed) {
  hello(px4_heartbeat());
  mv::Odometry wrong = px4_odometry();
  wrong.frame_id = 8;  // MAV_FRAME_BODY_NED
  mv::Odometry nan = px4_odometry();
  nan.x = std::nanf("");
  mv::Odometry failed = px4_odometry();
  failed.quality = -1;
  mv::Odometry zero_q = px4_odometry();
  zero_q.q = {0, 0, 0, 0};
  for (const auto& o : {wrong, nan, failed, zero_q}) {
    ASSERT_TRUE(px4_.send(transport_.local_port(), o));
  }
  ASSERT_TRUE(poll_until(*ap_, [this] {
    const auto& c = ap_->counters();
    return c.pose_wrong_frame + c.pose_invalid == 4;
  }));
  EXPECT_EQ(ap_->counters().pose_wrong_frame, 1U);
  saflip::hal::PoseEstimate e;
  EXPECT_FALSE(ap_->latest(e));
}

TEST_F(MavlinkLink, GivenArduPilotInGuidedWithPositionAndAttitude_WhenPaired_ThenThePoseIsTheirEnuCombination) {
  hello(ardupilot_heartbeat());
  EXPECT_EQ(ap_->status().kind, AutopilotKind::kArduPilot);
  EXPECT_TRUE(ap_->status().companion_mode);
  mv::LocalPositionNed p;
  p.time_boot_ms = 5000;
  p.x = 1.0F;
  p.y = 2.0F;
  p.z = -3.0F;
  p.vx = 0.1F;
  p.vy = 0.2F;
  p.vz = -0.3F;
  mv::AttitudeQuaternion a;
  a.time_boot_ms = 5010;
  a.q1 = 0.7071068F;  // heading 90 deg (east) in NED
  a.q4 = 0.7071068F;
  ASSERT_TRUE(px4_.send(transport_.local_port(), p));
  ASSERT_TRUE(px4_.send(transport_.local_port(), a));
  saflip::hal::PoseEstimate e;
  ASSERT_TRUE(poll_until(*ap_, [&] { return ap_->latest(e); }));
  EXPECT_NEAR(e.pose.p_map_m.x(), 2.0, 1e-6);
  EXPECT_NEAR(e.pose.p_map_m.y(), 1.0, 1e-6);
  EXPECT_NEAR(e.pose.p_map_m.z(), 3.0, 1e-6);
  EXPECT_NEAR(e.pose.yaw_rad(), 0.0, 1e-6);  // east is ENU yaw 0
  EXPECT_NEAR(e.v_map_m_s.x(), 0.2, 1e-6);
  EXPECT_NEAR(e.v_map_m_s.z(), 0.3, 1e-6);
  // Attitudes half a second away from the position are not paired with it: the first one,
  // replaced by the second before a position came, is counted.
  a.time_boot_ms = 5600;
  ASSERT_TRUE(px4_.send(transport_.local_port(), a));
  a.time_boot_ms = 5620;
  ASSERT_TRUE(px4_.send(transport_.local_port(), a));
  ASSERT_TRUE(poll_until(*ap_, [this] { return ap_->counters().pose_unpaired == 1; }));
  EXPECT_EQ(ap_->counters().poses, 1U);
  // ArduPilot in LOITER (5): not the companion's turn.
  ASSERT_TRUE(px4_.send(transport_.local_port(), ardupilot_heartbeat(5)));
  ASSERT_TRUE(poll_until(*ap_, [this] { return !ap_->status().companion_mode; }));
}

TEST_F(MavlinkLink, GivenALearnedPeer_WhenAStrangerSendsAHeartbeat_ThenItIsRefusedAndCounted) {
  hello(px4_heartbeat());
  UdpPeer stranger(1, 1);
  ASSERT_TRUE(stranger.send(transport_.local_port(), ardupilot_heartbeat()));
  ASSERT_TRUE(poll_until(*ap_, [this] { return ap_->counters().transport.foreign_source == 1; }));
  EXPECT_EQ(ap_->status().kind, AutopilotKind::kPx4);
}

TEST(MavlinkLinkConfigured, GivenAConfiguredPeer_WhenOthersSend_ThenOnlyThePeerIsHeardAndItIsServedAtOnce) {
  UdpPeer px4(1, 1);
  UdpPeer stranger(1, 1);
  ml::UdpTransport t;
  std::string err;
  ASSERT_TRUE(t.open(loopback("127.0.0.1", px4.port()), err)) << err;
  ml::MavlinkAutopilot ap({}, t);
  ap.service(mono_ns(), {});  // the heartbeat goes out before the autopilot was ever heard
  std::vector<mv::Frame> frames;
  px4.receive(frames, 500);
  ASSERT_EQ(messages<mv::Heartbeat>(frames).size(), 1U);
  ASSERT_TRUE(stranger.send(t.local_port(), px4_heartbeat()));
  ASSERT_TRUE(px4.send(t.local_port(), ardupilot_heartbeat()));
  ASSERT_TRUE(poll_until(ap, [&] { return ap.status().heard; }));
  EXPECT_EQ(ap.status().kind, AutopilotKind::kArduPilot);
  EXPECT_EQ(t.counters().foreign_source, 1U);
  ml::LinkEvent e;
  ASSERT_TRUE(ap.pop_event(e));
  EXPECT_EQ(e.kind, ml::LinkEventKind::kAutopilotFound);  // no peer to learn: it was configured
}

TEST(MavlinkLinkConfigured, GivenBadTransportSettings_WhenOpened_ThenTheErrorNamesTheSetting) {
  ml::UdpTransport t;
  std::string err;
  EXPECT_FALSE(t.open(loopback("not.an.ip", 14550), err));
  EXPECT_NE(err.find("peer_address"), std::string::npos) << err;
  EXPECT_FALSE(t.open(loopback("127.0.0.1", 0), err));
  EXPECT_NE(err.find("peer_port"), std::string::npos) << err;
  ml::UdpTransportConfig c = loopback();
  c.bind_address = "300.1.1.1";
  EXPECT_FALSE(t.open(c, err));
  EXPECT_NE(err.find("bind_address"), std::string::npos) << err;
  ml::SerialTransport s;
  EXPECT_FALSE(s.open({"/dev/saflip-no-such-tty", 57600}, err));
  EXPECT_NE(err.find("/dev/saflip-no-such-tty"), std::string::npos) << err;
  EXPECT_FALSE(s.open({"/dev/null", 12345}, err));
  EXPECT_NE(err.find("baud 12345"), std::string::npos) << err;
  EXPECT_FALSE(s.open({"/dev/null", 57600}, err));
  EXPECT_NE(err.find("not a terminal"), std::string::npos) << err;
  EXPECT_TRUE(ml::serial_baud_supported(921600));
  EXPECT_FALSE(ml::serial_baud_supported(1234));
}

TEST_F(MavlinkLink, GivenAPoseAndThenAReference_WhenServiced_ThenHeartbeatAndSetpointsGoOutInNedWithYawConverted) {
  hello(px4_heartbeat());
  ASSERT_TRUE(px4_.send(transport_.local_port(), px4_odometry()));
  saflip::hal::PoseEstimate e;
  ASSERT_TRUE(poll_until(*ap_, [&] { return ap_->latest(e); }));
  const std::int64_t t0 = mono_ns();
  ap_->service(t0, {});
  auto frames = received();
  const auto hb = messages<mv::Heartbeat>(frames);
  ASSERT_EQ(hb.size(), 1U);
  EXPECT_EQ(hb[0].type, mv::kMavTypeOnboardController);
  EXPECT_EQ(hb[0].autopilot, mv::kMavAutopilotInvalid);
  EXPECT_EQ(hb[0].system_status, 4U);
  EXPECT_EQ(frames[0].compid, 191U);
  EXPECT_EQ(frames[0].sysid, 1U);
  // No reference yet: the stream holds where the vehicle is.
  auto sp = messages<mv::SetPositionTargetLocalNed>(frames);
  ASSERT_EQ(sp.size(), 1U);
  EXPECT_EQ(sp[0].type_mask, 0x09F8);
  EXPECT_EQ(sp[0].coordinate_frame, mv::kMavFrameLocalNed);
  EXPECT_EQ(sp[0].target_system, 1U);
  EXPECT_EQ(sp[0].target_component, 1U);
  EXPECT_FLOAT_EQ(sp[0].x, 12.5F);
  EXPECT_FLOAT_EQ(sp[0].y, -3.25F);
  EXPECT_FLOAT_EQ(sp[0].z, -8.0F);
  EXPECT_NEAR(sp[0].yaw, kPi / 4.0, 1e-6);
  // A reference at ENU (1, 2, 3) facing east (yaw 0): NED (2, 1, -3), heading 90 deg.
  saflip::hal::Reference ref;
  ref.t_ns = t0;
  ref.pose.p_map_m = {1.0, 2.0, 3.0};
  ref.pose.yaw_rad = 0.0;
  ASSERT_TRUE(ap_->send(ref));
  ap_->service(t0 + 50'000'000, {});
  frames = received();
  sp = messages<mv::SetPositionTargetLocalNed>(frames);
  ASSERT_EQ(sp.size(), 1U);
  EXPECT_FLOAT_EQ(sp[0].x, 2.0F);
  EXPECT_FLOAT_EQ(sp[0].y, 1.0F);
  EXPECT_FLOAT_EQ(sp[0].z, -3.0F);
  EXPECT_NEAR(sp[0].yaw, kPi / 2.0, 1e-6);
  EXPECT_EQ(sp[0].time_boot_ms, 50U);
  EXPECT_TRUE(messages<mv::Heartbeat>(frames).empty());  // next one at t0 + 1 s
  // A non-finite reference is refused and never streamed.
  ref.pose.p_map_m.x() = std::nan("");
  EXPECT_FALSE(ap_->send(ref));
  EXPECT_EQ(ap_->counters().references_invalid, 1U);
}

TEST_F(MavlinkLink, GivenServiceEvery10msForTwoSeconds_WhenCounted_ThenSetpointsAre20HzAndHeartbeats1Hz) {
  hello(px4_heartbeat());
  saflip::hal::Reference ref;
  ref.pose.p_map_m = {1.0, 2.0, 3.0};
  ASSERT_TRUE(ap_->send(ref));
  std::vector<mv::Frame> frames;
  for (std::int64_t t = 0; t < 2'000'000'000; t += 10'000'000) {
    ap_->service(t, {t < 1'000'000'000 ? ml::CompanionState::kActive : ml::CompanionState::kCritical});
    px4_.receive(frames);
  }
  px4_.receive(frames, 200);
  const auto hb = messages<mv::Heartbeat>(frames);
  EXPECT_EQ(messages<mv::SetPositionTargetLocalNed>(frames).size(), 40U);
  ASSERT_EQ(hb.size(), 2U);
  EXPECT_EQ(hb[0].system_status, 4U);  // MAV_STATE_ACTIVE
  EXPECT_EQ(hb[1].system_status, 5U);  // MAV_STATE_CRITICAL, from the caller's health
  EXPECT_EQ(px4_.parser().counters().seq_lost, 0U);
}

TEST_F(MavlinkLink, GivenAResetCounterChangeOrAJump_WhenPolled_ThenTheEpochAdvancesAndOldReferencesAreNotSent) {
  hello(px4_heartbeat());
  ASSERT_TRUE(px4_.send(transport_.local_port(), px4_odometry(12.5F, 2)));
  ASSERT_TRUE(poll_until(*ap_, [this] { return ap_->counters().poses == 1; }));
  const std::int64_t planned = mono_ns();
  saflip::hal::Reference ref;
  ref.t_ns = planned;
  ref.pose.p_map_m = {10.0, 20.0, 5.0};
  ASSERT_TRUE(ap_->send(ref));
  events(*ap_);
  ASSERT_TRUE(px4_.send(transport_.local_port(), px4_odometry(12.5F, 3)));  // estimator reset
  ASSERT_TRUE(poll_until(*ap_, [this] { return ap_->counters().poses == 2; }));
  saflip::hal::PoseEstimate e;
  ASSERT_TRUE(ap_->latest(e));
  EXPECT_EQ(e.reset_epoch, 1U);
  auto ev = events(*ap_);
  ASSERT_EQ(ev.size(), 1U);
  EXPECT_EQ(ev[0].kind, ml::LinkEventKind::kPoseReset);
  EXPECT_EQ(ev[0].reset_epoch, 1U);
  // The reference planned before the reset is gone: the stream holds at the new estimate.
  {
    saflip::core::ViewPose sp;
    ASSERT_TRUE(ap_->current_setpoint(sp));
    EXPECT_NEAR(sp.p_map_m.y(), 12.5, 1e-6);
  }
  EXPECT_FALSE(ap_->send(ref));  // issued before the reset
  EXPECT_EQ(ap_->counters().references_refused, 1U);
  ref.t_ns = mono_ns();
  EXPECT_TRUE(ap_->send(ref));
  // A 10 m jump with the same reset_counter is a reset too.
  ASSERT_TRUE(px4_.send(transport_.local_port(), px4_odometry(22.5F, 3)));
  ASSERT_TRUE(poll_until(*ap_, [this] { return ap_->counters().poses == 3; }));
  ASSERT_TRUE(ap_->latest(e));
  EXPECT_EQ(e.reset_epoch, 2U);
  ev = events(*ap_);
  ASSERT_EQ(ev.size(), 1U);
  EXPECT_GT(ev[0].jump_m, 9.0);
  // A small move is not.
  ASSERT_TRUE(px4_.send(transport_.local_port(), px4_odometry(22.6F, 3)));
  ASSERT_TRUE(poll_until(*ap_, [this] { return ap_->counters().poses == 4; }));
  ASSERT_TRUE(ap_->latest(e));
  EXPECT_EQ(e.reset_epoch, 2U);
  EXPECT_EQ(ap_->counters().pose_resets, 2U);
}

TEST_F(MavlinkLink, GivenACaptureRequest_WhenTriggered_ThenTheCameraGetsImageStartCaptureAndItsAnswersAreEvents) {
  hello(px4_heartbeat());
  events(*ap_);
  saflip::hal::CaptureRequest req;
  req.sequence = 7;
  ASSERT_TRUE(ap_->trigger(req));
  const auto cmds = messages<mv::CommandLong>(received());
  ASSERT_EQ(cmds.size(), 1U);
  EXPECT_EQ(cmds[0].command, 2000U);
  EXPECT_EQ(cmds[0].target_system, 1U);
  EXPECT_EQ(cmds[0].target_component, 100U);
  EXPECT_EQ(cmds[0].param[2], 1.0F);  // one image
  EXPECT_EQ(cmds[0].param[3], 7.0F);  // its sequence number
  // The camera component (100) of the autopilot's system answers through the same address.
  mv::FrameWriter camera(1, 100);
  mv::FrameBuffer buf{};
  mv::CommandAck ack;
  ack.command = 2000;
  ack.target_system = 1;
  ack.target_component = 191;
  std::size_t n = camera.write(ack, buf);
  ASSERT_TRUE(px4_.send_bytes(transport_.local_port(), buf.data(), n));
  ack.target_component = 190;  // for a ground station: not ours
  n = camera.write(ack, buf);
  ASSERT_TRUE(px4_.send_bytes(transport_.local_port(), buf.data(), n));
  mv::CameraTriggerMsg trig;
  trig.seq = 7;
  trig.time_usec = 1700000000123456ULL;
  n = camera.write(trig, buf);
  ASSERT_TRUE(px4_.send_bytes(transport_.local_port(), buf.data(), n));
  std::vector<ml::LinkEvent> ev;
  ASSERT_TRUE(poll_until(*ap_, [&] {
    const auto more = events(*ap_);
    ev.insert(ev.end(), more.begin(), more.end());
    return ev.size() >= 2;
  }));
  ASSERT_EQ(ev.size(), 2U);
  EXPECT_EQ(ev[0].kind, ml::LinkEventKind::kCommandAck);
  EXPECT_EQ(ev[0].command, 2000U);
  EXPECT_EQ(ev[0].result, 0U);
  EXPECT_EQ(ev[0].compid, 100U);
  EXPECT_EQ(ev[1].kind, ml::LinkEventKind::kCameraTrigger);
  EXPECT_EQ(ev[1].camera_seq, 7U);
  EXPECT_EQ(ev[1].time_usec, 1700000000123456ULL);
  EXPECT_EQ(ap_->counters().captures_sent, 1U);
}

TEST_F(MavlinkLink, GivenALongOperatorText_WhenSent_ThenStatustextCarriesItsSeverityAndFirst50Characters) {
  hello(px4_heartbeat());
  const std::string text = "saflip: landmark 2 of 4 reached, sweep 3, 17 images taken so far";
  ASSERT_TRUE(ap_->send_text(saflip::hal::TextSeverity::kWarning, text));
  const auto frames = received();
  const auto st = messages<mv::StatusText>(frames);
  ASSERT_EQ(st.size(), 1U);
  EXPECT_EQ(st[0].severity, 4U);
  EXPECT_EQ(std::string(st[0].text.data(), st[0].text_length()), text.substr(0, 50));
  EXPECT_EQ(frames[0].len, 51U);  // all 50 characters used: no terminating NUL
}

TEST_F(MavlinkLink, GivenTimesync_WhenTheAutopilotAsksOrAnswers_ThenRequestsAreAnsweredAndTheOffsetIsMeasured) {
  hello(px4_heartbeat());
  events(*ap_);
  mv::Timesync req;
  req.ts1 = 123456789;
  ASSERT_TRUE(px4_.send(transport_.local_port(), req));
  ASSERT_TRUE(poll_until(*ap_, [this] { return ap_->counters().timesync_answered == 1; }));
  auto ts = messages<mv::Timesync>(received());
  ASSERT_EQ(ts.size(), 1U);
  EXPECT_EQ(ts[0].ts1, 123456789);
  EXPECT_GT(ts[0].tc1, 0);
  // Our request, and the autopilot's answer from a clock 5 s ahead.
  const std::int64_t now = mono_ns();
  ap_->service(now, {});
  ts = messages<mv::Timesync>(received());
  ASSERT_EQ(ts.size(), 1U);
  EXPECT_EQ(ts[0].tc1, 0);
  EXPECT_EQ(ts[0].ts1, now);
  mv::Timesync answer;
  answer.tc1 = mono_ns() + 5'000'000'000LL;
  answer.ts1 = now;
  ASSERT_TRUE(px4_.send(transport_.local_port(), answer));
  ASSERT_TRUE(poll_until(*ap_, [this] { return ap_->counters().timesync_rtt_ns > 0; }));
  EXPECT_NEAR(static_cast<double>(ap_->counters().timesync_offset_ns), 5e9, 0.5e9);
  bool seen = false;
  for (const auto& e : events(*ap_)) {
    seen = seen || e.kind == ml::LinkEventKind::kTimesync;
  }
  EXPECT_TRUE(seen);
}

TEST_F(MavlinkLink, GivenAWarmLink_WhenFramesFlowBothWaysFor200Cycles_ThenPollServiceAndPopEventAllocateNothing) {
  hello(px4_heartbeat());
  // Pre-encoded autopilot traffic: heartbeat, odometry, a camera trigger, a timesync request.
  std::vector<std::uint8_t> burst;
  mv::FrameBuffer buf{};
  const auto add = [&](std::size_t n) { burst.insert(burst.end(), buf.begin(), buf.begin() + static_cast<long>(n)); };
  add(px4_.writer().write(px4_heartbeat(), buf));
  add(px4_.writer().write(px4_odometry(), buf));
  add(px4_.writer().write(mv::Timesync{0, 42, 1, 191}, buf));
  mv::FrameWriter camera(1, 100);
  add(camera.write(mv::CameraTriggerMsg{1, 7}, buf));
  std::int64_t now = mono_ns();
  saflip::hal::PoseEstimate e;
  saflip::hal::Reference ref;
  ml::LinkEvent ev;
  saflip::hal::CaptureRequest req;
  std::uint64_t events_seen = 0;
  const auto cycle = [&](int k) {
    px4_.send_bytes(transport_.local_port(), burst.data(), burst.size());
    ap_->poll(now);
    if (ap_->latest(e)) {
      ref.t_ns = now;
      ref.pose = saflip::core::ViewPose{e.pose.p_map_m, e.pose.yaw_rad()};
      ap_->send(ref);
    }
    if (k % 10 == 0) {
      req.sequence = static_cast<std::uint32_t>(k);
      ap_->trigger(req);
      ap_->send_text(saflip::hal::TextSeverity::kInfo, "saflip: view pose reached");
    }
    ap_->service(now, {});
    while (ap_->pop_event(ev)) {
      ++events_seen;
    }
    (void)ap_->status();
    (void)ap_->counters();
    px4_.discard();
    now += 20'000'000;
  };
  for (int k = 0; k < 20; ++k) {
    cycle(k);
  }
  const std::uint64_t sent_before = ap_->counters().frames_sent;
  const std::uint64_t poses_before = ap_->counters().poses;
  saflip::test::AllocGuard guard;
  for (int k = 0; k < 200; ++k) {
    cycle(k);
  }
  const auto stats = guard.stop();
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(stats));
  EXPECT_GE(ap_->counters().poses - poses_before, 190U);  // frames really flowed in ...
  // ... and out: 200 TIMESYNC answers, 80 setpoints (20 Hz over 4 s), 20 captures, 20 texts, and
  // 4 heartbeats and 4 TIMESYNC requests (1 Hz).
  EXPECT_EQ(ap_->counters().frames_sent - sent_before, 200U + 80U + 20U + 20U + 4U + 4U);
  EXPECT_GT(events_seen, 190U);
}

TEST(MavlinkSerial, GivenAPtyAsTheSerialLine_WhenTheAutopilotWritesByteByByte_ThenFramesArriveAndRepliesGoBack) {
  int master = -1;
  int slave = -1;
  std::array<char, 128> name{};
  ASSERT_EQ(openpty(&master, &slave, name.data(), nullptr, nullptr), 0);
  ml::SerialTransport serial;
  std::string err;
  ASSERT_TRUE(serial.open({name.data(), 115200}, err)) << err;
  ::close(slave);  // the transport holds its own descriptor
  ml::MavlinkAutopilot ap({}, serial);
  mv::FrameWriter px4(1, 1);
  mv::FrameBuffer buf{};
  std::vector<std::uint8_t> stream;
  for (std::size_t n : {px4.write(ardupilot_heartbeat(), buf), std::size_t{0}}) {
    stream.insert(stream.end(), buf.begin(), buf.begin() + static_cast<long>(n));
  }
  const std::size_t n_odo = px4.write(px4_odometry(), buf);
  stream.insert(stream.end(), buf.begin(), buf.begin() + static_cast<long>(n_odo));
  for (const std::uint8_t b : stream) {  // one write per byte: frames split everywhere
    ASSERT_EQ(::write(master, &b, 1), 1);
    ap.poll(mono_ns());
  }
  saflip::hal::PoseEstimate e;
  ASSERT_TRUE(poll_until(ap, [&] { return ap.latest(e) && ap.status().heard; }));
  EXPECT_EQ(ap.status().kind, AutopilotKind::kArduPilot);
  EXPECT_NEAR(e.pose.p_map_m.y(), 12.5, 1e-6);
  EXPECT_EQ(ap.counters().parser.dropped_total(), 0U);
  ap.service(mono_ns(), {});
  std::array<std::uint8_t, 1024> rx{};
  mv::Parser p;
  std::vector<std::uint32_t> ids;
  for (int tries = 0; tries < 100 && ids.size() < 3; ++tries) {
    const ssize_t n = ::read(master, rx.data(), rx.size());
    if (n > 0) {
      std::span<const std::uint8_t> in(rx.data(), static_cast<std::size_t>(n));
      mv::Frame f;
      while (p.parse(in, f) != mv::ParseEvent::kNeedMore) {
        ids.push_back(f.msgid);
      }
    } else {
      timespec ts{0, 1'000'000};
      nanosleep(&ts, nullptr);
    }
  }
  EXPECT_EQ(ids,
            (std::vector<std::uint32_t>{mv::Heartbeat::kId, mv::SetPositionTargetLocalNed::kId, mv::Timesync::kId}));
  ::close(master);
}
