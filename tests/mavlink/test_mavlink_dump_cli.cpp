// `saflip mavlink dump` end to end: the real binary listens on a loopback port; the test sends it
// node-mavlink's golden frames and frames that must be dropped, and reads back one JSON object per
// frame (every field the golden file lists, with its value) and per drop (with its reason).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "golden_json.hpp"
#include "saflip/mavlink/crc.hpp"
#include "saflip/mavlink/frame.hpp"
#include "udp_peer.hpp"

namespace mv = saflip::drivers::mavlink;
namespace g = saflip::test::mavlink;
using nlohmann::json;

extern char** environ;

namespace {

const char* kKeyHex = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f";

mv::SigningKey key() {
  mv::SigningKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) {
    k[i] = static_cast<std::uint8_t>(i);
  }
  return k;
}

// The dump running in the background: stdout to a file, stderr read until it says its port.
class Dump {
 public:
  explicit Dump(std::vector<std::string> args) {
    out_path_ = std::string(SAFLIP_TEST_OUTPUT_DIR) + "/mavlink_dump_" + std::to_string(::getpid()) + ".out";
    int err[2];
    if (::pipe(err) != 0) {
      return;
    }
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, err[1], 2);
    posix_spawn_file_actions_addclose(&fa, err[0]);
    args.insert(args.begin(), {SAFLIP_CLI, "mavlink", "dump"});
    std::vector<char*> argv;
    for (auto& a : args) {
      argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    const int rc = posix_spawn(&pid_, SAFLIP_CLI, &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(err[1]);
    if (rc != 0) {
      pid_ = -1;
      ::close(err[0]);
      return;
    }
    err_ = fdopen(err[0], "r");
    // "saflip mavlink dump: listening on 127.0.0.1:PORT"
    char line[512];
    while (err_ != nullptr && std::fgets(line, sizeof line, err_) != nullptr) {
      stderr_ += line;
      const char* at = std::strstr(line, "listening on ");
      if (at != nullptr) {
        port_ = static_cast<std::uint16_t>(std::stoi(std::strrchr(line, ':') + 1));
        break;
      }
    }
  }
  Dump(const Dump&) = delete;
  Dump& operator=(const Dump&) = delete;
  ~Dump() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      wait();
    }
    if (err_ != nullptr) {
      std::fclose(err_);
    }
    std::remove(out_path_.c_str());
  }
  [[nodiscard]] std::uint16_t port() const { return port_; }
  /// Waits for the dump to exit (it stops by itself after --count lines); returns its exit code.
  int wait() {
    int status = 0;
    if (pid_ > 0 && ::waitpid(pid_, &status, 0) == pid_) {
      pid_ = -1;
      char line[4096];
      while (err_ != nullptr && std::fgets(line, sizeof line, err_) != nullptr) {
        stderr_ += line;
      }
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    return -1;
  }
  [[nodiscard]] std::vector<std::string> lines() const {
    std::ifstream in(out_path_);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) {
      out.push_back(l);
    }
    return out;
  }
  [[nodiscard]] const std::string& err() const { return stderr_; }

 private:
  pid_t pid_ = -1;
  FILE* err_ = nullptr;
  std::string out_path_;
  std::string stderr_;
  std::uint16_t port_ = 0;
};

std::vector<std::uint8_t> frame_bytes(mv::FrameWriter& w, const mv::Heartbeat& hb, std::uint64_t ts = 0) {
  mv::FrameBuffer buf{};
  const std::size_t n = w.write(hb, buf, ts);
  return {buf.begin(), buf.begin() + static_cast<long>(n)};
}

}  // namespace

TEST(MavlinkDumpCli, GivenGoldenFramesAndBadOnes_WhenDumpedAsJson_ThenEveryFrameHasItsFieldsAndEveryDropItsReason) {
  const json golden = g::load_golden();
  Dump dump({"--udp", "0", "--bind", "127.0.0.1", "--json", "--count", "18", "--key", kKeyHex});
  ASSERT_NE(dump.port(), 0) << dump.err();
  saflip::test::mavlink::UdpPeer peer;
  // One datagram with all 13 golden frames.
  std::vector<std::uint8_t> all;
  for (const json& c : golden["cases"]) {
    const auto b = g::from_hex(c["frame_hex"].get<std::string>());
    all.insert(all.end(), b.begin(), b.end());
  }
  ASSERT_TRUE(peer.send_bytes(dump.port(), all.data(), all.size()));
  // Then: a signed frame it can verify, one signed with another key, a corrupted frame, an
  // unknown message and a MAVLink 1 frame, one datagram each.
  mv::FrameWriter w(1, 1);
  w.set_signing(key(), 0);
  mv::Heartbeat hb;
  hb.autopilot = mv::kMavAutopilotPx4;
  const auto good_signed = frame_bytes(w, hb, 100);
  mv::SigningKey other = key();
  other[0] = 0xFF;
  w.set_signing(other, 0);
  const auto bad_signed = frame_bytes(w, hb, 101);
  w.clear_signing();
  auto corrupted = frame_bytes(w, hb);
  corrupted[11] ^= 0x40U;
  mv::FrameBuffer buf{};
  const std::vector<std::uint8_t> payload = {1, 2, 3};
  const std::size_t n_unknown = w.write_payload(4242, 0, payload, buf);
  const std::vector<std::uint8_t> unknown(buf.begin(), buf.begin() + static_cast<long>(n_unknown));
  std::vector<std::uint8_t> v1 = {mv::kMagicV1, 9, 0, 1, 1, 0, 0, 0, 0, 0, 2, 12, 0, 4, 3};
  std::uint16_t crc = mv::crc_accumulate(mv::kCrcInit, std::span<const std::uint8_t>(v1).subspan(1));
  crc = mv::crc_accumulate(crc, mv::Heartbeat::kCrcExtra);
  v1.push_back(static_cast<std::uint8_t>(crc));
  v1.push_back(static_cast<std::uint8_t>(crc >> 8U));
  const std::array<const std::vector<std::uint8_t>*, 5> datagrams = {&good_signed, &bad_signed, &corrupted, &unknown,
                                                                     &v1};
  for (const auto* d : datagrams) {
    ASSERT_TRUE(peer.send_bytes(dump.port(), d->data(), d->size()));
  }
  ASSERT_EQ(dump.wait(), 0) << dump.err();
  const auto lines = dump.lines();
  ASSERT_EQ(lines.size(), 18U) << dump.err();
  for (std::size_t i = 0; i < 13; ++i) {
    const json& c = golden["cases"][i];
    SCOPED_TRACE(c["name"].get<std::string>());
    const json j = json::parse(lines[i]);
    EXPECT_EQ(j["msgid"], c["msgid"]);
    EXPECT_EQ(j["name"], c["msgname"]);
    EXPECT_EQ(j["sysid"], c["sysid"]);
    EXPECT_EQ(j["compid"], c["compid"]);
    EXPECT_EQ(j["seq"], c["seq"]);
    EXPECT_EQ(j["src"], "127.0.0.1:" + std::to_string(peer.port()));
    EXPECT_EQ(j["fields"].size(), c["fields"].size());
    for (const auto& [name, want] : c["fields"].items()) {
      ASSERT_TRUE(j["fields"].contains(name)) << name;
      EXPECT_TRUE(g::same_value(j["fields"][name], want)) << name;
    }
  }
  const json s = json::parse(lines[13]);
  EXPECT_EQ(s["name"], "HEARTBEAT");
  EXPECT_EQ(s["signed"], true);
  const std::vector<std::string> drops = {"bad_signature", "bad_crc", "unknown_message", "mavlink1"};
  for (std::size_t i = 0; i < drops.size(); ++i) {
    const json d = json::parse(lines[14 + i]);
    EXPECT_EQ(d["drop"], drops[i]);
  }
  EXPECT_EQ(json::parse(lines[16])["msgid"], 4242);
  EXPECT_NE(dump.err().find("\"frames\":14"), std::string::npos) << dump.err();
}

TEST(MavlinkDumpCli, GivenAHeartbeat_WhenDumpedAsText_ThenOneLineNamesTheMessageAndEveryField) {
  Dump dump({"--udp", "0", "--bind", "127.0.0.1", "--count", "1"});
  ASSERT_NE(dump.port(), 0) << dump.err();
  const auto b = g::from_hex(g::load_golden()["cases"][0]["frame_hex"].get<std::string>());
  saflip::test::mavlink::UdpPeer peer;
  ASSERT_TRUE(peer.send_bytes(dump.port(), b.data(), b.size()));
  ASSERT_EQ(dump.wait(), 0) << dump.err();
  const auto lines = dump.lines();
  ASSERT_EQ(lines.size(), 1U);
  for (const char* want : {"HEARTBEAT(0)", "sysid=1", "compid=1", "seq=17", "type=2", "autopilot=12", "base_mode=157",
                           "custom_mode=393216", "system_status=4", "mavlink_version=3"}) {
    EXPECT_NE(lines[0].find(want), std::string::npos) << want << " in " << lines[0];
  }
}
