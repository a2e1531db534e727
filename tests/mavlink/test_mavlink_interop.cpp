// saflip's MAVLink codec against an independent implementation, node-mavlink (npm, generated from
// the official XML): node-mavlink serialises frames that saflip parses, and saflip writes frames
// that node-mavlink parses, for every message saflip speaks, including signed frames and truncated
// payloads; both sides produce the same bytes for the same message.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "golden_json.hpp"
#include "saflip/mavlink/fields.hpp"
#include "saflip/mavlink/frame.hpp"

namespace mv = saflip::drivers::mavlink;
namespace g = saflip::test::mavlink;
using nlohmann::json;

namespace {

const char* kKeyHex = "5a5b5c5d5e5f606162636465666768696a6b6c6d6e6f70717273747576777879";
constexpr std::int64_t kSigningEpochMs = 1'420'070'400'000;  // 2015-01-01 UTC

mv::SigningKey key() {
  return [] {
    mv::SigningKey k{};
    for (std::size_t i = 0; i < k.size(); ++i) {
      k[i] = static_cast<std::uint8_t>(0x5a + i);
    }
    return k;
  }();
}

std::string run(const std::string& args) {
  const std::string cmd = std::string("NODE_PATH='") + SAFLIP_MAVLINK_NODE_MODULES + "' '" + SAFLIP_NODE_EXECUTABLE +
                          "' '" + SAFLIP_MAVLINK_PEER_DIR + "/interop.cjs' " + args;
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) {
    return out;
  }
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) {
    out.append(buf.data(), n);
  }
  const int status = ::pclose(p);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
  return out;
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    const std::size_t j = s.find('\n', i);
    out.push_back(s.substr(i, j == std::string::npos ? std::string::npos : j - i));
    if (j == std::string::npos) {
      break;
    }
    i = j + 1;
  }
  return out;
}

// A field in golden.json's notation.
json golden_value(float v) {
  return std::isnan(v) ? json("NaN") : json(static_cast<double>(v));
}
json golden_value(std::uint64_t v) {
  return std::to_string(v);
}
json golden_value(std::int64_t v) {
  return std::to_string(v);
}
template <typename T>
requires(std::is_integral_v<T>) json golden_value(T v) {
  return v;
}
json golden_value(const std::array<char, 50>& v) {
  return std::string(v.data(), strnlen(v.data(), v.size()));
}
template <std::size_t N>
json golden_value(const std::array<float, N>& v) {
  json a = json::array();
  for (const float x : v) {
    a.push_back(golden_value(x));
  }
  return a;
}

struct Case {
  std::string msgname;
  std::uint32_t msgid = 0;
  std::uint8_t sysid = 1;
  std::uint8_t compid = 1;
  std::uint8_t seq = 0;
  bool sign = false;
  std::int64_t timestamp_ms = 0;
  json fields;
  std::vector<std::uint8_t> saflip_frame;  // what saflip writes for it
};

template <typename M>
Case make_case(const char* name, const M& m, std::uint8_t compid, std::uint8_t seq, bool sign) {
  Case c;
  c.msgname = name;
  c.msgid = M::kId;
  c.compid = compid;
  c.seq = seq;
  c.sign = sign;
  c.timestamp_ms = kSigningEpochMs + 300'000'000'000LL + seq;  // 2024, distinct per frame
  c.fields = json::object();
  mv::for_each_field(m, [&c](const char* field, const auto& v) { c.fields[field] = golden_value(v); });
  mv::FrameWriter w(c.sysid, c.compid);
  w.set_next_seq(seq);
  if (sign) {
    w.set_signing(key(), 0);
  }
  mv::FrameBuffer buf{};
  const std::size_t n = w.write(m, buf, static_cast<std::uint64_t>(c.timestamp_ms - kSigningEpochMs) * 100U);
  c.saflip_frame.assign(buf.begin(), buf.begin() + static_cast<long>(n));
  return c;
}

// Every message saflip speaks, with values unlike the golden file's; a few signed, and several
// whose payload ends in zeros so that both sides must truncate it.
std::vector<Case> cases() {
  std::vector<Case> out;
  mv::Heartbeat hb;
  hb.type = mv::kMavTypeOnboardController;
  hb.autopilot = mv::kMavAutopilotInvalid;
  hb.system_status = 5;
  out.push_back(make_case("HEARTBEAT", hb, 191, 1, false));
  out.push_back(make_case("HEARTBEAT", hb, 191, 2, true));
  mv::SetPositionTargetLocalNed sp;
  sp.time_boot_ms = 4242;
  sp.target_system = 1;
  sp.target_component = 1;
  sp.type_mask = mv::kTypeMaskPositionYaw;
  sp.x = -21.25F;
  sp.y = 7.5F;
  sp.z = -12.0F;
  sp.yaw = -2.3561945F;
  out.push_back(make_case("SET_POSITION_TARGET_LOCAL_NED", sp, 191, 3, false));
  out.push_back(make_case("SET_POSITION_TARGET_LOCAL_NED", sp, 191, 4, true));
  mv::PositionTargetLocalNed pt;
  static_cast<mv::PositionTargetFields&>(pt) = sp;
  pt.vx = 0.5F;
  out.push_back(make_case("POSITION_TARGET_LOCAL_NED", pt, 1, 5, false));
  mv::Odometry o;
  o.time_usec = 9876543210123ULL;
  o.x = -1.0F;
  o.y = 2.5F;
  o.z = -30.0F;
  o.q = {0.5F, 0.5F, -0.5F, 0.5F};
  o.vx = 3.0F;
  o.yawspeed = -0.2F;
  o.pose_covariance[0] = 0.01F;
  o.pose_covariance[20] = 0.04F;
  o.velocity_covariance[0] = std::nanf("");
  o.reset_counter = 9;
  o.estimator_type = 2;
  o.quality = -1;
  out.push_back(make_case("ODOMETRY", o, 1, 6, true));
  o.quality = 0;
  o.estimator_type = 0;  // the last two extension bytes zero: truncated
  out.push_back(make_case("ODOMETRY", o, 1, 7, false));
  mv::LocalPositionNed lp;
  lp.time_boot_ms = 123456;
  lp.x = 100.0F;
  lp.vz = -1.25F;
  out.push_back(make_case("LOCAL_POSITION_NED", lp, 1, 8, false));
  mv::AttitudeQuaternion aq;
  aq.time_boot_ms = 123460;
  aq.q1 = 0.9659258F;
  aq.q4 = -0.258819F;
  aq.repr_offset_q = {1.0F, 0.0F, 0.0F, 0.0F};
  out.push_back(make_case("ATTITUDE_QUATERNION", aq, 1, 9, false));
  aq.repr_offset_q = {0.0F, 0.0F, 0.0F, 0.0F};  // the extension all zeros: cut away
  out.push_back(make_case("ATTITUDE_QUATERNION", aq, 1, 10, false));
  mv::CommandLong cl;
  cl.target_system = 1;
  cl.target_component = 100;
  cl.command = mv::kMavCmdImageStartCapture;
  cl.param[2] = 1.0F;
  cl.param[3] = 42.0F;
  out.push_back(make_case("COMMAND_LONG", cl, 191, 11, false));
  mv::CommandAck ack;
  ack.command = mv::kMavCmdImageStartCapture;
  ack.result = 4;  // MAV_RESULT_FAILED; no extensions: 3 bytes
  out.push_back(make_case("COMMAND_ACK", ack, 100, 12, false));
  ack.result_param2 = -7;
  ack.target_system = 1;
  ack.target_component = 191;
  out.push_back(make_case("COMMAND_ACK", ack, 100, 13, true));
  mv::Timesync ts;
  ts.tc1 = 1234567890123LL;
  ts.ts1 = 987654321LL;
  ts.target_system = 1;
  ts.target_component = 1;
  out.push_back(make_case("TIMESYNC", ts, 191, 14, false));
  mv::CameraTriggerMsg ct;
  ct.time_usec = 1700000000999999ULL;
  ct.seq = 42;
  out.push_back(make_case("CAMERA_TRIGGER", ct, 100, 15, false));
  mv::StatusText st;
  const std::string text = "saflip: HOLD, autopilot heartbeat lost for 3.0 s!";  // 50 characters
  std::memcpy(st.text.data(), text.data(), std::min(text.size(), st.text.size()));
  st.severity = 2;
  out.push_back(make_case("STATUSTEXT", st, 191, 16, false));
  mv::StatusText short_text;
  std::memcpy(short_text.text.data(), "ok", 2);
  out.push_back(make_case("STATUSTEXT", short_text, 191, 17, true));
  return out;
}

std::string write_file(const std::string& name, const std::string& content) {
  const std::string path = std::string(SAFLIP_TEST_OUTPUT_DIR) + "/" + name;
  std::ofstream(path) << content;
  return path;
}

}  // namespace

TEST(MavlinkInterop, GivenFramesNodeMavlinkSerialised_WhenSaflipParsesThem_ThenFieldsHeadersAndSignaturesMatch) {
  const auto all = cases();
  json spec = json::array();
  for (const Case& c : all) {
    spec.push_back({{"msgname", c.msgname},
                    {"sysid", c.sysid},
                    {"compid", c.compid},
                    {"seq", c.seq},
                    {"sign", c.sign},
                    {"timestamp_ms", c.timestamp_ms},
                    {"fields", c.fields}});
  }
  const std::string path = write_file("interop_spec.json", spec.dump());
  const auto hex = lines_of(run("encode '" + path + "' " + kKeyHex));
  ASSERT_EQ(hex.size(), all.size());
  mv::Parser with_key;
  with_key.set_signing_key(key());
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Case& c = all[i];
    SCOPED_TRACE(c.msgname + " seq " + std::to_string(c.seq));
    const auto bytes = g::from_hex(hex[i]);
    // The same message gives the same bytes on both sides: truncation, CRC and signature alike.
    EXPECT_EQ(hex[i], g::to_hex(c.saflip_frame.data(), c.saflip_frame.size()));
    mv::Frame f;
    std::span<const std::uint8_t> in(bytes);
    ASSERT_EQ(with_key.parse(in, f), mv::ParseEvent::kFrame) << mv::drop_reason_name(with_key.last_drop().reason);
    EXPECT_EQ(f.msgid, c.msgid);
    EXPECT_EQ(f.seq, c.seq);
    EXPECT_EQ(f.compid, c.compid);
    EXPECT_EQ(f.is_signed, c.sign);
    std::size_t checked = 0;
    mv::visit_frame(f, [&](const auto& m) {
      mv::for_each_field(m, [&](const char* name, const auto& v) {
        EXPECT_TRUE(g::field_equals(v, c.fields[name])) << name;
        ++checked;
      });
    });
    EXPECT_EQ(checked, c.fields.size());
    if (c.sign) {  // without the key, or with another, node-mavlink's signed frames are refused
      mv::Parser no_key;
      std::span<const std::uint8_t> again(bytes);
      EXPECT_EQ(no_key.parse(again, f), mv::ParseEvent::kDrop);
      EXPECT_EQ(no_key.last_drop().reason, mv::DropReason::kSignedNoKey);
      mv::Parser other;
      mv::SigningKey k = key();
      k[31] ^= 1U;
      other.set_signing_key(k);
      std::span<const std::uint8_t> third(bytes);
      EXPECT_EQ(other.parse(third, f), mv::ParseEvent::kDrop);
      EXPECT_EQ(other.last_drop().reason, mv::DropReason::kBadSignature);
    }
  }
  EXPECT_EQ(with_key.counters().dropped_total(), 0U);
}

TEST(MavlinkInterop, GivenFramesSaflipWrote_WhenNodeMavlinkParsesThem_ThenItAcceptsEveryOneWithTheSameFields) {
  const auto all = cases();
  std::string hex;
  for (const Case& c : all) {
    hex += g::to_hex(c.saflip_frame.data(), c.saflip_frame.size()) + "\n";
  }
  const std::string path = write_file("interop_frames.hex", hex);
  const auto out = lines_of(run("decode '" + path + "' " + kKeyHex));
  ASSERT_EQ(out.size(), all.size() + 1);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Case& c = all[i];
    SCOPED_TRACE(c.msgname + " seq " + std::to_string(c.seq));
    const json j = json::parse(out[i]);
    EXPECT_EQ(j["msgid"], c.msgid);
    EXPECT_EQ(j["name"], c.msgname);
    EXPECT_EQ(j["seq"], c.seq);
    EXPECT_EQ(j["sysid"], c.sysid);
    EXPECT_EQ(j["compid"], c.compid);
    EXPECT_EQ(j["len"].get<std::size_t>(), c.saflip_frame[1]);
    EXPECT_EQ(j["signed"], c.sign);
    if (c.sign) {
      EXPECT_EQ(j["signature_ok"], true);
    }
    ASSERT_EQ(j["fields"].size(), c.fields.size());
    for (const auto& [name, want] : c.fields.items()) {
      ASSERT_TRUE(j["fields"].contains(name)) << name;
      // node-mavlink's value, read the way golden values are, equals what saflip encoded.
      EXPECT_TRUE(g::same_value(j["fields"][name], want)) << name;
    }
  }
  const json summary = json::parse(out.back())["summary"];
  EXPECT_EQ(summary["valid"], all.size());
  EXPECT_EQ(summary["invalid"], 0);
}
