// The flight application over hal (DESIGN 6, notes/mavlink.md): the mission advances only while
// the autopilot is armed and in the companion's mode, pauses and resumes where it was, holds when
// the heartbeat stops (then returns when so configured), triggers the camera at each view pose
// reached, tells the operator in rate-limited lines, and allocates nothing per cycle. The autopilot
// here is a test double at the hal level; the real MAVLink link is tested against node-mavlink.
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cycle_fakes.hpp"
#include "saflip/rt/flight_app.hpp"
#include "saflip/test/alloc_guard.hpp"

namespace {

using saflip::core::MissionState;
using saflip::core::ViewPose;
using saflip::hal::TextSeverity;
using saflip::rt::CompanionState;

// The autopilot's side at the hal level. Fixed storage: no allocation in the guarded test.
class FakeAutopilot final : public saflip::hal::AutopilotLink,
                            public saflip::hal::CameraTrigger,
                            public saflip::hal::OperatorText,
                            public saflip::rt::AutopilotDriver {
 public:
  [[nodiscard]] saflip::hal::AutopilotStatus status() const override { return status_; }
  bool trigger(const saflip::hal::CaptureRequest& r) override {
    if (triggers < requests.size()) {
      requests[triggers] = r;
    }
    ++triggers;
    pending_ack = true;
    return true;
  }
  bool send_text(TextSeverity s, std::string_view text) override {
    if (texts < lines.size()) {
      lines[texts].severity = s;
      lines[texts].size = text.copy(lines[texts].text.data(), lines[texts].text.size());
    }
    ++texts;
    return true;
  }
  void poll(std::int64_t now_ns) override {
    now = now_ns;
    if (beating) {
      status_.heard = true;
      status_.last_heartbeat_t_ns = now_ns;
    }
  }
  void service(std::int64_t /*now_ns*/, CompanionState state) override {
    last_state = state;
    ++services;
  }
  bool pop_camera_event(saflip::rt::CameraEvent& out) override {
    if (!pending_ack) {
      return false;
    }
    pending_ack = false;
    out = saflip::rt::CameraEvent{saflip::rt::CameraEvent::Kind::kAck, now, 0, 0};
    return true;
  }
  void set_mode(bool armed, bool companion) {
    status_.armed = armed;
    status_.companion_mode = companion;
    status_.kind = saflip::hal::AutopilotKind::kPx4;
  }
  [[nodiscard]] bool said(std::string_view part, TextSeverity s) const {
    for (std::size_t i = 0; i < texts && i < lines.size(); ++i) {
      const std::string_view t(lines[i].text.data(), lines[i].size);
      if (lines[i].severity == s && t.find(part) != std::string_view::npos) {
        return true;
      }
    }
    return false;
  }

  struct Line {
    TextSeverity severity = TextSeverity::kInfo;
    std::array<char, 64> text{};
    std::size_t size = 0;
  };
  bool beating = true;
  bool pending_ack = false;
  std::int64_t now = 0;
  std::array<saflip::hal::CaptureRequest, 256> requests{};
  std::size_t triggers = 0;
  std::array<Line, 256> lines{};
  std::size_t texts = 0;
  std::uint64_t services = 0;
  CompanionState last_state = CompanionState::kStandby;

 private:
  saflip::hal::AutopilotStatus status_{};
};

struct AppRig {
  AppRig() : vehicle(ViewPose{{0.0, 0.0, 10.0}, 0.0}), lidar(vehicle) {
    route.add({saflip::test::kWallX, 0.0, 10.0});
    route.add({saflip::test::kWallX, 60.0, 10.0});
    route.add({saflip::test::kWallX, 60.0, 30.0});
  }
  bool init(const saflip::rt::AppConfig& cfg = {}) {
    const saflip::rt::CycleIo io{&lidar, &imu, &vehicle, &vehicle, nullptr, events.get()};
    if (!cycle.init(saflip::rt::CycleConfig{}, params, route, io)) {
      return false;
    }
    return app.init(cfg, {&cycle, &ap, &ap, &ap, &ap, captures.get(), nullptr});
  }
  void step() {
    t_ns += 20'000'000;  // 50 Hz
    vehicle.now_ns = t_ns;
    app.run_cycle(t_ns);
  }
  void run_until(MissionState s, int max_cycles) {
    for (int i = 0; i < max_cycles && cycle.state() != s; ++i) {
      step();
    }
  }

  saflip::test::IdealVehicle vehicle;
  saflip::test::WallLidar lidar;
  saflip::test::SteadyImu imu;
  FakeAutopilot ap;
  saflip::core::PlannerParams params{};
  saflip::core::MissionRoute route{};
  std::unique_ptr<saflip::rt::EventRing> events = std::make_unique<saflip::rt::EventRing>();
  std::unique_ptr<saflip::rt::CaptureRing> captures = std::make_unique<saflip::rt::CaptureRing>();
  saflip::rt::FlightCycle cycle;
  saflip::rt::FlightApp app;
  std::int64_t t_ns = 1'000'000'000;
};

TEST(FlightApp, GivenMissingInterface_WhenInit_ThenRefused) {
  AppRig rig;
  const saflip::rt::CycleIo io{&rig.lidar, &rig.imu, &rig.vehicle, &rig.vehicle, nullptr, nullptr};
  ASSERT_TRUE(rig.cycle.init(saflip::rt::CycleConfig{}, rig.params, rig.route, io));
  EXPECT_FALSE(rig.app.init({}, {&rig.cycle, &rig.ap, nullptr, &rig.ap, &rig.ap, nullptr, nullptr}));
}

TEST(FlightApp, GivenArmedButNotOffboard_WhenRun_ThenMissionNeverStartsAndHoldIsStreamed) {
  AppRig rig;
  ASSERT_TRUE(rig.init());
  rig.ap.set_mode(true, false);
  rig.vehicle.follow = false;
  for (int i = 0; i < 150; ++i) {
    rig.step();
  }
  EXPECT_EQ(rig.cycle.state(), MissionState::kIdle);
  EXPECT_TRUE(rig.vehicle.last.hold);
  EXPECT_TRUE(rig.vehicle.last.pose.p_map_m.isApprox(Eigen::Vector3d(0.0, 0.0, 10.0)));
  EXPECT_GT(rig.vehicle.sent, 140U);  // streamed every cycle, so PX4 may enter OFFBOARD
  EXPECT_EQ(rig.ap.triggers, 0U);
  EXPECT_EQ(rig.ap.last_state, CompanionState::kStandby);
  EXPECT_EQ(rig.ap.services, 150U);
  EXPECT_TRUE(rig.ap.said("waiting for control", TextSeverity::kInfo));
}

TEST(FlightApp, GivenOffboard_WhenRun_ThenMissionFlownWithNumberedCapturesAndActiveHeartbeat) {
  AppRig rig;
  saflip::rt::AppConfig cfg;
  cfg.text_limits.min_interval_ns = 0;  // the ideal vehicle makes events faster than a real one
  ASSERT_TRUE(rig.init(cfg));
  rig.ap.set_mode(true, true);
  rig.run_until(MissionState::kInspect, 3000);
  rig.step();
  EXPECT_EQ(rig.ap.last_state, CompanionState::kActive);
  rig.run_until(MissionState::kDone, 3000);
  ASSERT_EQ(rig.cycle.state(), MissionState::kDone);
  ASSERT_GT(rig.ap.triggers, 10U);
  for (std::size_t i = 0; i < rig.ap.triggers; ++i) {
    EXPECT_EQ(rig.ap.requests[i].sequence, i + 1);
  }
  // Captures on horizontal sweeps carry the sweep number (from 0); vertical-switch ones carry -1.
  std::size_t on_sweep = 0;
  std::size_t off_sweep = 0;
  for (std::size_t i = 0; i < rig.ap.triggers; ++i) {
    on_sweep += rig.ap.requests[i].sweep >= 0 ? 1U : 0U;
    off_sweep += rig.ap.requests[i].sweep == -1 ? 1U : 0U;
  }
  EXPECT_GT(on_sweep, 5U);
  EXPECT_GT(off_sweep, 0U);
  EXPECT_EQ(on_sweep + off_sweep, rig.ap.triggers);
  // The ring holds every request and the camera's ack after it.
  saflip::rt::CaptureEntry e;
  std::size_t requests = 0;
  std::size_t acks = 0;
  while (rig.captures->try_pop(e)) {
    requests += e.kind == saflip::rt::CaptureEntry::Kind::kRequest ? 1U : 0U;
    acks += e.kind == saflip::rt::CaptureEntry::Kind::kCamera ? 1U : 0U;
  }
  EXPECT_EQ(requests, rig.ap.triggers);
  EXPECT_EQ(acks, rig.ap.triggers);
  EXPECT_TRUE(rig.ap.said("landmark reached", TextSeverity::kInfo));
  // Done but still in OFFBOARD: holds and keeps streaming until the pilot takes over.
  EXPECT_FALSE(rig.app.finished());
  rig.ap.set_mode(true, false);
  rig.step();
  EXPECT_TRUE(rig.app.finished());
}

TEST(FlightApp, GivenInspecting_WhenModeLeavesOffboardAndReturns_ThenPausedThenResumedAtSameLandmark) {
  AppRig rig;
  rig.params.safety.hold_timeout_ns = 2'000'000'000;  // paused for twice as long below
  saflip::rt::AppConfig cfg;
  cfg.text_limits.min_interval_ns = 0;  // the ideal vehicle makes events faster than a real one
  ASSERT_TRUE(rig.init(cfg));
  rig.ap.set_mode(true, true);
  rig.run_until(MissionState::kInspect, 3000);
  for (int i = 0; i < 50; ++i) {
    rig.step();
  }
  const std::uint32_t landmark = rig.cycle.planner().mission().landmark();
  const std::size_t captures = rig.ap.triggers;
  rig.ap.set_mode(true, false);  // the pilot switches to position mode
  rig.vehicle.follow = false;
  for (int i = 0; i < 200; ++i) {
    rig.step();
  }
  EXPECT_TRUE(rig.cycle.paused());
  EXPECT_EQ(rig.cycle.planner().mission().landmark(), landmark);
  EXPECT_EQ(rig.ap.triggers, captures);  // no images while paused
  EXPECT_TRUE(rig.vehicle.last.hold);
  EXPECT_TRUE(rig.ap.said("paused", TextSeverity::kInfo));
  EXPECT_EQ(rig.app.counters().pauses, 1U);
  rig.ap.set_mode(true, true);
  rig.vehicle.follow = true;
  rig.step();
  EXPECT_FALSE(rig.cycle.paused());
  EXPECT_EQ(rig.app.counters().resumes, 2U);  // the first handover and this one
  EXPECT_EQ(rig.cycle.planner().mission().landmark(), landmark);
  rig.run_until(MissionState::kDone, 4000);
  EXPECT_EQ(rig.cycle.state(), MissionState::kDone);
}

TEST(FlightApp, GivenInspecting_WhenHeartbeatStops_ThenHoldAfterTimeoutAndCriticalText) {
  AppRig rig;
  rig.params.safety.hold_timeout_ns = 2'000'000'000;
  ASSERT_TRUE(rig.init());
  rig.ap.set_mode(true, true);
  rig.run_until(MissionState::kInspect, 3000);
  rig.vehicle.follow = false;  // hovering: the ideal vehicle would otherwise finish within 3 s
  rig.ap.beating = false;
  const std::int64_t stopped = rig.t_ns;
  while (!rig.app.link_lost() && rig.t_ns - stopped < 5'000'000'000) {
    rig.step();
  }
  ASSERT_TRUE(rig.app.link_lost());
  EXPECT_GE(rig.t_ns - stopped, 3'000'000'000);
  EXPECT_LE(rig.t_ns - stopped, 3'000'000'000 + 20'000'000);
  EXPECT_TRUE(rig.cycle.paused());
  EXPECT_TRUE(rig.vehicle.last.hold);
  EXPECT_TRUE(rig.ap.said("heartbeat lost: HOLD", TextSeverity::kCritical));
  EXPECT_EQ(rig.ap.last_state, CompanionState::kCritical);
  // Action hold: still holding long after the hold timeout.
  for (int i = 0; i < 150; ++i) {
    rig.step();
  }
  EXPECT_TRUE(rig.cycle.paused());
  EXPECT_EQ(rig.cycle.state(), MissionState::kInspect);
}

TEST(FlightApp, GivenActionReturn_WhenHeartbeatStaysLost_ThenReturnsAfterHoldTimeout) {
  AppRig rig;
  rig.params.safety.hold_timeout_ns = 2'000'000'000;
  saflip::rt::AppConfig cfg;
  cfg.link_lost_action = saflip::rt::LinkLostAction::kReturn;
  ASSERT_TRUE(rig.init(cfg));
  rig.ap.set_mode(true, true);
  rig.run_until(MissionState::kInspect, 3000);
  rig.vehicle.follow = false;
  rig.ap.beating = false;
  const std::int64_t stopped = rig.t_ns;
  rig.run_until(MissionState::kReturn, 400);
  ASSERT_EQ(rig.cycle.state(), MissionState::kReturn);
  // Lost after 3 s, RETURN after the hold timeout on top.
  EXPECT_GE(rig.t_ns - stopped, 5'000'000'000);
  EXPECT_LE(rig.t_ns - stopped, 5'000'000'000 + 40'000'000);
  rig.vehicle.follow = true;
  EXPECT_EQ(rig.app.counters().link_returns, 1U);
  EXPECT_TRUE(rig.ap.said("lost: RETURN", TextSeverity::kCritical));
  rig.run_until(MissionState::kDone, 4000);
  EXPECT_EQ(rig.cycle.state(), MissionState::kDone);
  EXPECT_TRUE(rig.app.finished());  // done and the link gone: the program may end
}

TEST(FlightApp, GivenRunning_WhenStoppedWithHold_ThenLastSetpointIsHoldAndOperatorTold) {
  AppRig rig;
  ASSERT_TRUE(rig.init());
  rig.ap.set_mode(true, true);
  rig.run_until(MissionState::kInspect, 3000);
  rig.app.stop_with_hold(rig.t_ns + 20'000'000);
  EXPECT_TRUE(rig.vehicle.last.hold);
  EXPECT_TRUE(rig.ap.said("stopping: HOLD", TextSeverity::kWarning));
}

TEST(FlightApp, GivenMissionInOffboard_WhenCyclesRun_ThenNoAllocationNoPageFault) {
  AppRig rig;
  ASSERT_TRUE(rig.init());
  rig.ap.set_mode(true, true);
  for (int i = 0; i < 60; ++i) {
    rig.step();
  }
  ASSERT_NE(rig.cycle.state(), MissionState::kIdle);
  saflip::test::AllocGuard guard;
  for (int i = 0; i < 30; ++i) {
    rig.step();
  }
  rig.ap.set_mode(true, false);  // pause and its text
  for (int i = 0; i < 5; ++i) {
    rig.step();
  }
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(guard.stop()));
}

// --- operator text -------------------------------------------------------------------------

class TextSink final : public saflip::hal::OperatorText {
 public:
  bool send_text(TextSeverity s, std::string_view text) override {
    sent.emplace_back(s, std::string(text));
    return true;
  }
  std::vector<std::pair<TextSeverity, std::string>> sent;
};

saflip::rt::TextLine line(std::string_view s) {
  saflip::rt::TextLine l;
  l.add(s);
  return l;
}

TEST(OperatorTexts, GivenBurst_WhenServiced_ThenOnePerIntervalWorstFirst) {
  saflip::rt::OperatorTexts texts;
  TextSink sink;
  texts.queue(TextSeverity::kInfo, line("a"));
  texts.queue(TextSeverity::kInfo, line("b"));
  texts.queue(TextSeverity::kCritical, line("c"));
  std::int64_t t = 0;
  for (int i = 0; i < 10; ++i, t += 100'000'000) {  // 1 s at 10 Hz; interval 0.5 s
    texts.service(t, sink);
  }
  ASSERT_EQ(sink.sent.size(), 2U);
  EXPECT_EQ(sink.sent[0].second, "c");
  EXPECT_EQ(sink.sent[1].second, "a");
  texts.service(t, sink);
  ASSERT_EQ(sink.sent.size(), 3U);
  EXPECT_EQ(sink.sent[2].second, "b");
}

TEST(OperatorTexts, GivenSameLineRepeated_WhenServiced_ThenRepeatDroppedWithinWindow) {
  saflip::rt::OperatorTexts texts;
  TextSink sink;
  texts.queue(TextSeverity::kWarning, line("hold"));
  texts.service(0, sink);
  texts.queue(TextSeverity::kWarning, line("hold"));
  texts.service(1'000'000'000, sink);
  EXPECT_EQ(sink.sent.size(), 1U);
  EXPECT_EQ(texts.counters().repeats_dropped, 1U);
  texts.queue(TextSeverity::kWarning, line("hold"));
  texts.service(7'000'000'000, sink);
  EXPECT_EQ(sink.sent.size(), 2U);
}

TEST(OperatorTexts, GivenFullQueue_WhenQueued_ThenCountedAndLongLinesCut) {
  saflip::rt::OperatorTexts texts;
  for (std::size_t i = 0; i < saflip::rt::OperatorTexts::kCapacity; ++i) {
    EXPECT_TRUE(texts.queue(TextSeverity::kInfo, line("x")));
  }
  EXPECT_FALSE(texts.queue(TextSeverity::kInfo, line("y")));
  EXPECT_EQ(texts.counters().queue_full, 1U);
  saflip::rt::TextLine l;
  l.add(std::string(80, 'z')).add(std::uint64_t{42});
  EXPECT_EQ(l.view().size(), saflip::rt::TextLine::kMax);
  saflip::rt::TextLine n;
  n.add("n=").add(std::uint64_t{1234567});
  EXPECT_EQ(n.view(), "n=1234567");
}

}  // namespace
