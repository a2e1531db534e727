// peer/fake_autopilot.cjs (node-mavlink) playing PX4 and ArduPilot against MavlinkAutopilot over
// loopback UDP: the script other suites use for end-to-end tests does what its header says
// (heartbeat and modes, pose streams, following setpoints, recording what it receives, stdin
// commands), and the driver understands it.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "saflip/mavlink_link/mavlink_autopilot.hpp"
#include "saflip/mavlink_link/udp_transport.hpp"

namespace ml = saflip::drivers::mavlink_link;
using nlohmann::json;

extern char** environ;

namespace {

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

class FakeAutopilotProcess {
 public:
  FakeAutopilotProcess(std::uint16_t target_port, const std::vector<std::string>& extra, const std::string& record)
      : record_(record) {
    int in[2];
    int out[2];
    if (::pipe(in) != 0 || ::pipe(out) != 0) {
      return;
    }
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, in[0], 0);
    posix_spawn_file_actions_adddup2(&fa, out[1], 1);
    posix_spawn_file_actions_addclose(&fa, in[1]);
    posix_spawn_file_actions_addclose(&fa, out[0]);
    std::vector<std::string> args = {SAFLIP_NODE_EXECUTABLE,
                                     std::string(SAFLIP_MAVLINK_PEER_DIR) + "/fake_autopilot.cjs",
                                     "--target",
                                     "127.0.0.1:" + std::to_string(target_port),
                                     "--record",
                                     record};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (auto& a : args) {
      argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    std::vector<std::string> env_strings = {std::string("NODE_PATH=") + SAFLIP_MAVLINK_NODE_MODULES};
    for (char** e = environ; *e != nullptr; ++e) {
      if (std::strncmp(*e, "NODE_PATH=", 10) != 0) {
        env_strings.emplace_back(*e);
      }
    }
    std::vector<char*> envp;
    for (auto& e : env_strings) {
      envp.push_back(e.data());
    }
    envp.push_back(nullptr);
    if (posix_spawn(&pid_, SAFLIP_NODE_EXECUTABLE, &fa, nullptr, argv.data(), envp.data()) != 0) {
      pid_ = -1;
    }
    posix_spawn_file_actions_destroy(&fa);
    ::close(in[0]);
    ::close(out[1]);
    stdin_ = in[1];
    stdout_ = fdopen(out[0], "r");
    ready_ = json::parse(line());
  }
  FakeAutopilotProcess(const FakeAutopilotProcess&) = delete;
  FakeAutopilotProcess& operator=(const FakeAutopilotProcess&) = delete;
  ~FakeAutopilotProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
    }
    if (stdin_ >= 0) {
      ::close(stdin_);
    }
    if (stdout_ != nullptr) {
      std::fclose(stdout_);
    }
  }
  /// The next line it printed (blocks until there is one).
  std::string line() {
    char buf[4096];
    return stdout_ != nullptr && std::fgets(buf, sizeof buf, stdout_) != nullptr ? std::string(buf) : "{}";
  }
  void command(const std::string& c) { (void)!::write(stdin_, (c + "\n").data(), c.size() + 1); }
  int quit() {
    command("quit");
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  [[nodiscard]] const json& ready() const { return ready_; }
  [[nodiscard]] std::vector<json> recorded() const {
    std::vector<json> out;
    std::ifstream in(record_);
    for (std::string l; std::getline(in, l);) {
      out.push_back(json::parse(l));
    }
    return out;
  }

 private:
  pid_t pid_ = -1;
  int stdin_ = -1;
  FILE* stdout_ = nullptr;
  std::string record_;
  json ready_;
};

// Runs the companion's cycle at 50 Hz until `done` (bounded, so a broken peer fails the test
// rather than hanging it).
template <typename Done>
bool fly_until(ml::MavlinkAutopilot& ap, Done done, int max_cycles = 500) {
  for (int i = 0; i < max_cycles; ++i) {
    const std::int64_t now = mono_ns();
    ap.poll(now);
    ap.service(now, {});
    if (done()) {
      return true;
    }
    timespec ts{0, 20'000'000};
    nanosleep(&ts, nullptr);
  }
  return false;
}

ml::UdpTransportConfig loopback() {
  ml::UdpTransportConfig c;
  c.bind_address = "127.0.0.1";
  c.local_port = 0;
  return c;
}

}  // namespace

TEST(FakeAutopilot, GivenItPlaysPx4_WhenTheCompanionFlies_ThenModesPoseSetpointsAndRecordingWorkAsDocumented) {
  ml::UdpTransport t;
  std::string err;
  ASSERT_TRUE(t.open(loopback(), err)) << err;
  ml::MavlinkAutopilot ap({}, t);
  const std::string record = std::string(SAFLIP_TEST_OUTPUT_DIR) + "/fake_px4.jsonl";
  FakeAutopilotProcess px4(t.local_port(), {"--autopilot", "px4", "--pose", "0,0,-10,0"}, record);
  ASSERT_EQ(px4.ready()["event"], "ready");
  ASSERT_TRUE(fly_until(ap, [&] { return ap.status().heard && ap.counters().poses > 10; }));
  EXPECT_EQ(ap.status().kind, saflip::hal::AutopilotKind::kPx4);
  EXPECT_TRUE(ap.status().armed);
  EXPECT_TRUE(ap.status().companion_mode);  // starts in OFFBOARD
  // Fly 4 m north (ENU y): it follows the setpoint stream.
  saflip::hal::Reference ref;
  ref.t_ns = mono_ns();
  ref.pose.p_map_m = {0.0, 4.0, 10.0};
  ref.pose.yaw_rad = 0.0;
  ASSERT_TRUE(ap.send(ref));
  saflip::hal::PoseEstimate e;
  ASSERT_TRUE(fly_until(ap, [&] { return ap.latest(e) && e.pose.p_map_m.y() > 3.9; }));
  EXPECT_NEAR(e.pose.p_map_m.x(), 0.0, 0.05);
  EXPECT_NEAR(e.pose.p_map_m.z(), 10.0, 0.05);
  // The operator takes over (POSCTL), then hands back; then the autopilot goes silent.
  px4.command("mode position");
  ASSERT_TRUE(fly_until(ap, [&] { return !ap.status().companion_mode; }));
  px4.command("mode offboard");
  ASSERT_TRUE(fly_until(ap, [&] { return ap.status().companion_mode; }));
  px4.command("heartbeat stop");
  px4.command("status");
  EXPECT_TRUE(fly_until(ap, [&] { return ap.counters().poses > 200; }));  // poses keep coming
  const std::int64_t last_hb = ap.status().last_heartbeat_t_ns;
  EXPECT_GT(mono_ns() - last_hb, 1'000'000'000LL);  // no heartbeat for over a second
  EXPECT_EQ(px4.quit(), 0);
  const auto frames = px4.recorded();
  std::size_t heartbeats = 0;
  std::size_t setpoints = 0;
  for (const json& f : frames) {
    if (f["name"] == "HEARTBEAT") {
      ++heartbeats;
      EXPECT_EQ(f["compid"], 191);
      EXPECT_EQ(f["fields"]["type"], 18);
      EXPECT_EQ(f["fields"]["autopilot"], 8);
    } else if (f["name"] == "SET_POSITION_TARGET_LOCAL_NED") {
      ++setpoints;
      EXPECT_EQ(f["fields"]["type_mask"], 2552);
      EXPECT_EQ(f["fields"]["coordinate_frame"], 1);
    }
  }
  EXPECT_GE(heartbeats, 3U);
  EXPECT_GT(setpoints, 3 * heartbeats);  // 20 Hz against 1 Hz
}

TEST(FakeAutopilot, GivenItPlaysArduPilot_WhenPolled_ThenGuidedAndThePairedPoseArriveAndTheCameraAnswers) {
  ml::UdpTransport t;
  std::string err;
  ASSERT_TRUE(t.open(loopback(), err)) << err;
  ml::MavlinkAutopilot ap({}, t);
  const std::string record = std::string(SAFLIP_TEST_OUTPUT_DIR) + "/fake_ardupilot.jsonl";
  FakeAutopilotProcess apm(t.local_port(), {"--autopilot", "ardupilot", "--pose", "1,2,-3,90"}, record);
  ASSERT_EQ(apm.ready()["event"], "ready");
  saflip::hal::PoseEstimate e;
  ASSERT_TRUE(fly_until(ap, [&] { return ap.status().heard && ap.latest(e); }));
  EXPECT_EQ(ap.status().kind, saflip::hal::AutopilotKind::kArduPilot);
  EXPECT_TRUE(ap.status().companion_mode);  // GUIDED
  EXPECT_NEAR(e.pose.p_map_m.x(), 2.0, 1e-4);
  EXPECT_NEAR(e.pose.p_map_m.y(), 1.0, 1e-4);
  EXPECT_NEAR(e.pose.p_map_m.z(), 3.0, 1e-4);
  EXPECT_NEAR(e.pose.yaw_rad(), 0.0, 1e-4);  // heading east
  saflip::hal::CaptureRequest req;
  req.sequence = 3;
  ASSERT_TRUE(ap.trigger(req));
  std::vector<ml::LinkEvent> events;
  ASSERT_TRUE(fly_until(ap, [&] {
    ml::LinkEvent ev;
    while (ap.pop_event(ev)) {
      events.push_back(ev);
    }
    return !events.empty() && events.back().kind == ml::LinkEventKind::kCameraTrigger;
  }));
  EXPECT_EQ(events.back().camera_seq, 3U);
  apm.command("mode loiter");
  ASSERT_TRUE(fly_until(ap, [&] { return !ap.status().companion_mode; }));
  EXPECT_EQ(ap.status().custom_mode, 5U);
  EXPECT_EQ(ap.counters().pose_unpaired, 0U);
  EXPECT_EQ(apm.quit(), 0);
}
