// The MAVLink 2 codec's own behaviour: checksum and SHA-256 against their published check
// values, truncation and zero-fill, the streaming parser on datagrams and on a byte stream, every
// drop reason, sequence gaps per peer, signing, and no allocation on the receive path.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "saflip/mavlink/crc.hpp"
#include "saflip/mavlink/frame.hpp"
#include "saflip/mavlink/sha256.hpp"
#include "saflip/test/alloc_guard.hpp"

namespace mv = saflip::drivers::mavlink;

namespace {

std::vector<std::uint8_t> bytes_of(const std::string& s) {
  return {s.begin(), s.end()};
}

std::string hex(const mv::Sha256::Digest& d) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (const std::uint8_t b : d) {
    s += digits[b >> 4U];
    s += digits[b & 15U];
  }
  return s;
}

template <typename M>
std::vector<std::uint8_t> frame_of(const M& m, mv::FrameWriter& w, std::uint64_t ts = 0) {
  mv::FrameBuffer buf{};
  const std::size_t n = w.write(m, buf, ts);
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)};
}

// Recomputes a v2 frame's checksum after a test edited its header or payload.
void fix_crc(std::vector<std::uint8_t>& f, std::uint8_t crc_extra) {
  const std::size_t len = f[1];
  std::uint16_t crc = mv::crc_accumulate(mv::kCrcInit, std::span<const std::uint8_t>(f.data() + 1, 9 + len));
  crc = mv::crc_accumulate(crc, crc_extra);
  f[10 + len] = static_cast<std::uint8_t>(crc);
  f[11 + len] = static_cast<std::uint8_t>(crc >> 8U);
}

struct Parsed {
  std::vector<mv::Frame> frames;
  std::vector<mv::DropReason> drops;
};

Parsed parse_all(mv::Parser& p, std::span<const std::uint8_t> in, bool datagram = true) {
  Parsed out;
  mv::Frame f;
  for (;;) {
    const mv::ParseEvent ev = p.parse(in, f);
    if (ev == mv::ParseEvent::kNeedMore) {
      break;
    }
    if (ev == mv::ParseEvent::kFrame) {
      out.frames.push_back(f);
    } else {
      out.drops.push_back(p.last_drop().reason);
    }
  }
  if (datagram && p.end_of_datagram()) {
    out.drops.push_back(mv::DropReason::kTruncated);
  }
  return out;
}

mv::Heartbeat px4_heartbeat() {
  mv::Heartbeat hb;
  hb.type = mv::kMavTypeQuadrotor;
  hb.autopilot = mv::kMavAutopilotPx4;
  hb.base_mode = 157;
  hb.custom_mode = 6U << 16U;
  hb.system_status = 4;
  return hb;
}

mv::SigningKey key_of(std::uint8_t seed) {
  mv::SigningKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) {
    k[i] = static_cast<std::uint8_t>(seed + 7 * i);
  }
  return k;
}

}  // namespace

TEST(MavlinkCrc, GivenTheCheckString_WhenChecksummed_ThenItIsMcrf4xxsCheckValue) {
  const auto s = bytes_of("123456789");
  EXPECT_EQ(mv::crc_accumulate(mv::kCrcInit, s), 0x6F91);
}

TEST(MavlinkSha256, GivenTheFips180ExampleMessages_WhenHashed_ThenTheDigestsAreThePublishedOnes) {
  EXPECT_EQ(hex(mv::Sha256::of(bytes_of("abc"))), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(hex(mv::Sha256::of(bytes_of(""))), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(hex(mv::Sha256::of(bytes_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"))),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(
      hex(mv::Sha256::of(bytes_of("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklm"
                                  "nopqrlmnopqrsmnopqrstnopqrstu"))),
      "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  const std::vector<std::uint8_t> million(1'000'000, 'a');
  EXPECT_EQ(hex(mv::Sha256::of(million)), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(MavlinkSha256, GivenAMessageFedInPiecesOfEverySize_WhenFinished_ThenTheDigestIsTheOneShotDigest) {
  std::vector<std::uint8_t> msg(300);
  for (std::size_t i = 0; i < msg.size(); ++i) {
    msg[i] = static_cast<std::uint8_t>(i * 31 + 7);
  }
  const auto want = mv::Sha256::of(msg);
  for (std::size_t piece = 1; piece <= 130; ++piece) {
    mv::Sha256 s;
    for (std::size_t i = 0; i < msg.size(); i += piece) {
      s.update(std::span<const std::uint8_t>(msg).subspan(i, std::min(piece, msg.size() - i)));
    }
    EXPECT_EQ(s.finish(), want) << piece;
  }
}

TEST(MavlinkCodec, GivenAMessageEndingInZeros_WhenWritten_ThenTrailingZerosAreCutButNeverTheFirstByte) {
  mv::FrameWriter w(1, 191);
  mv::Heartbeat zero;
  zero.mavlink_version = 0;
  EXPECT_EQ(frame_of(zero, w)[1], 1U);  // all-zero payload: one byte stays
  mv::StatusText t;
  std::memcpy(t.text.data(), "hi", 2);
  EXPECT_EQ(frame_of(t, w)[1], 3U);  // severity + "hi"
  mv::Odometry o;
  o.quality = 5;
  EXPECT_EQ(frame_of(o, w)[1], mv::Odometry::kMaxBytes);  // the last extension byte is set
}

TEST(MavlinkCodec, GivenATruncatedFrame_WhenParsed_ThenTheMissingBytesReadAsZeros) {
  mv::FrameWriter w(1, 1);
  mv::CommandAck ack;
  ack.command = 2000;
  ack.result = 0;
  const auto f = frame_of(ack, w);
  ASSERT_EQ(f[1], 2U);  // command only: result and every extension are zero
  mv::Parser p;
  const Parsed got = parse_all(p, f);
  ASSERT_EQ(got.frames.size(), 1U);
  mv::CommandAck back;
  back.result = 9;
  back.target_component = 9;
  ASSERT_TRUE(mv::decode(got.frames[0], back));
  EXPECT_EQ(back.command, 2000U);
  EXPECT_EQ(back.result, 0U);
  EXPECT_EQ(back.target_component, 0U);
  mv::Heartbeat wrong;
  EXPECT_FALSE(mv::decode(got.frames[0], wrong));
}

TEST(MavlinkCodec, GivenEveryMessage_WhenWrittenAndParsed_ThenTheValuesComeBackUnchanged) {
  mv::FrameWriter w(7, 42);
  mv::Odometry o;
  o.time_usec = 0x0102030405060708ULL;
  o.x = 1.5F;
  o.q = {0.5F, -0.5F, 0.5F, -0.5F};
  o.pose_covariance[20] = 3.0F;
  o.velocity_covariance[0] = -1.0F;
  o.quality = -1;
  mv::Timesync ts;
  ts.tc1 = -5;
  ts.ts1 = 0x7FFFFFFFFFFFFFFFLL;
  ts.target_component = 3;
  mv::SetPositionTargetLocalNed sp;
  sp.x = 1.0F;
  sp.yaw_rate = 2.0F;
  sp.type_mask = mv::kTypeMaskPositionYaw;
  sp.target_system = 1;
  sp.target_component = 1;
  std::vector<std::uint8_t> stream;
  for (const auto& f : {frame_of(o, w), frame_of(ts, w), frame_of(sp, w)}) {
    stream.insert(stream.end(), f.begin(), f.end());
  }
  mv::Parser p;
  const Parsed got = parse_all(p, stream);
  ASSERT_EQ(got.frames.size(), 3U);
  mv::Odometry o2;
  ASSERT_TRUE(mv::decode(got.frames[0], o2));
  EXPECT_EQ(o2.time_usec, o.time_usec);
  EXPECT_EQ(o2.x, o.x);
  EXPECT_EQ(o2.q, o.q);
  EXPECT_EQ(o2.pose_covariance, o.pose_covariance);
  EXPECT_EQ(o2.velocity_covariance, o.velocity_covariance);
  EXPECT_EQ(o2.quality, -1);
  mv::Timesync ts2;
  ASSERT_TRUE(mv::decode(got.frames[1], ts2));
  EXPECT_EQ(ts2.tc1, -5);
  EXPECT_EQ(ts2.ts1, ts.ts1);
  EXPECT_EQ(ts2.target_component, 3U);
  mv::SetPositionTargetLocalNed sp2;
  ASSERT_TRUE(mv::decode(got.frames[2], sp2));
  EXPECT_EQ(sp2.x, 1.0F);
  EXPECT_EQ(sp2.yaw_rate, 2.0F);
  EXPECT_EQ(sp2.type_mask, mv::kTypeMaskPositionYaw);
  EXPECT_EQ(got.frames[2].seq, 2U);
  EXPECT_EQ(got.frames[2].sysid, 7U);
  EXPECT_EQ(got.frames[2].compid, 42U);
}

TEST(MavlinkParser, GivenFramesSplitAtEveryPossiblePoint_WhenStreamedLikeASerialLine_ThenEveryFrameArrivesOnce) {
  mv::FrameWriter w(1, 1);
  std::vector<std::uint8_t> stream = {0x00, 0x55, 0xAA};  // line noise before the first frame
  for (int i = 0; i < 5; ++i) {
    mv::Odometry o;
    o.x = static_cast<float>(i);
    const auto f = frame_of(o, w);
    stream.insert(stream.end(), f.begin(), f.end());
    const auto h = frame_of(px4_heartbeat(), w);
    stream.insert(stream.end(), h.begin(), h.end());
  }
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    mv::Parser p;
    std::vector<mv::Frame> got;
    std::size_t i = 0;
    while (i < stream.size()) {
      const std::size_t n = std::min<std::size_t>(1 + rng() % 40, stream.size() - i);
      const Parsed part = parse_all(p, std::span<const std::uint8_t>(stream).subspan(i, n), false);
      EXPECT_TRUE(part.drops.empty());
      got.insert(got.end(), part.frames.begin(), part.frames.end());
      i += n;
    }
    ASSERT_EQ(got.size(), 10U);
    for (int k = 0; k < 5; ++k) {
      mv::Odometry o;
      ASSERT_TRUE(mv::decode(got[2 * static_cast<std::size_t>(k)], o));
      EXPECT_EQ(o.x, static_cast<float>(k));
    }
    EXPECT_EQ(p.counters().garbage_bytes, 3U);
    EXPECT_EQ(p.counters().seq_lost, 0U);
  }
}

TEST(MavlinkParser, GivenACorruptedFrame_WhenParsed_ThenItIsABadCrcAndTheFrameAfterItStillArrives) {
  mv::FrameWriter w(1, 1);
  auto bad = frame_of(px4_heartbeat(), w);
  bad[12] ^= 0x01U;
  const auto good = frame_of(px4_heartbeat(), w);
  std::vector<std::uint8_t> in = bad;
  in.insert(in.end(), good.begin(), good.end());
  mv::Parser p;
  const Parsed got = parse_all(p, in);
  EXPECT_EQ(got.drops, std::vector<mv::DropReason>{mv::DropReason::kBadCrc});
  ASSERT_EQ(got.frames.size(), 1U);
  EXPECT_EQ(got.frames[0].seq, 1U);
  EXPECT_EQ(p.counters().drops(mv::DropReason::kBadCrc), 1U);
}

TEST(MavlinkParser, GivenAFrameWhoseLengthSwallowsTheNextFrame_WhenTheChecksumFails_ThenItResynchronisesOntoIt) {
  mv::FrameWriter w(1, 1);
  const auto good = frame_of(px4_heartbeat(), w);
  std::vector<std::uint8_t> in = {mv::kMagicV2, 40, 0, 0, 0, 1, 1, 0, 0, 0};  // claims 40 bytes
  in.insert(in.end(), good.begin(), good.end());
  in.resize(in.size() + 40, 0x11);  // then enough noise to complete the claimed frame
  mv::Parser p;
  const Parsed got = parse_all(p, in);
  ASSERT_EQ(got.frames.size(), 1U);
  EXPECT_EQ(got.drops.front(), mv::DropReason::kBadCrc);
}

TEST(MavlinkParser, GivenAnUnknownMessageId_WhenParsed_ThenItIsDroppedAsUnknownAndSkippedWhole) {
  mv::FrameWriter w(1, 1);
  const std::vector<std::uint8_t> payload = {1, 2, 3, mv::kMagicV2, 5};  // a magic byte inside
  mv::FrameBuffer buf{};
  const std::size_t n = w.write_payload(9999, 77, payload, buf);
  std::vector<std::uint8_t> in(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  const auto hb = frame_of(px4_heartbeat(), w);
  in.insert(in.end(), hb.begin(), hb.end());
  mv::Parser p;
  const Parsed got = parse_all(p, in);
  EXPECT_EQ(got.drops, std::vector<mv::DropReason>{mv::DropReason::kUnknownMessage});
  EXPECT_EQ(got.frames.size(), 1U);
  EXPECT_EQ(p.last_drop().msgid, 9999U);
}

TEST(MavlinkParser, GivenAnIncompatFlagItDoesNotKnow_WhenParsed_ThenTheFrameIsDropped) {
  mv::FrameWriter w(1, 1);
  auto f = frame_of(px4_heartbeat(), w);
  f[2] = 0x02;
  fix_crc(f, mv::Heartbeat::kCrcExtra);
  mv::Parser p;
  const Parsed got = parse_all(p, f);
  EXPECT_TRUE(got.frames.empty());
  EXPECT_EQ(got.drops, std::vector<mv::DropReason>{mv::DropReason::kUnknownIncompat});
}

TEST(MavlinkParser, GivenASignedFrame_WhenNoKeyIsConfigured_ThenItIsCountedAndDropped) {
  mv::FrameWriter w(1, 1);
  w.set_signing(key_of(1), 3);
  const auto f = frame_of(px4_heartbeat(), w, 1000);
  ASSERT_EQ(f.size(), 12U + 9U + 13U);
  mv::Parser p;
  const Parsed got = parse_all(p, f);
  EXPECT_TRUE(got.frames.empty());
  EXPECT_EQ(got.drops, std::vector<mv::DropReason>{mv::DropReason::kSignedNoKey});
}

TEST(MavlinkParser, GivenSignedFrames_WhenTheKeyMatches_ThenTheyAreAcceptedAndElseDroppedAsBadOrReplayed) {
  mv::FrameWriter w(1, 1);
  w.set_signing(key_of(1), 3);
  const auto first = frame_of(px4_heartbeat(), w, 1000);
  const auto second = frame_of(px4_heartbeat(), w, 1001);
  mv::Parser right;
  right.set_signing_key(key_of(1));
  Parsed got = parse_all(right, first);
  ASSERT_EQ(got.frames.size(), 1U);
  EXPECT_TRUE(got.frames[0].is_signed);
  EXPECT_EQ(got.frames[0].link_id, 3U);
  EXPECT_EQ(got.frames[0].signature_timestamp, 1000U);
  got = parse_all(right, first);  // the same frame again: a replay
  EXPECT_EQ(got.drops, std::vector<mv::DropReason>{mv::DropReason::kReplayedSignature});
  got = parse_all(right, second);
  EXPECT_EQ(got.frames.size(), 1U);
  mv::Parser wrong;
  wrong.set_signing_key(key_of(2));
  got = parse_all(wrong, first);
  EXPECT_EQ(got.drops, std::vector<mv::DropReason>{mv::DropReason::kBadSignature});
  auto tampered = first;
  tampered[tampered.size() - 1] ^= 0x80U;  // signature bytes are not under the CRC
  got = parse_all(right, tampered);
  EXPECT_EQ(got.drops, std::vector<mv::DropReason>{mv::DropReason::kBadSignature});
}

TEST(MavlinkParser, GivenAMavlink1Frame_WhenParsed_ThenItIsCountedAndDroppedWhole) {
  // MAVLink 1 HEARTBEAT: 0xFE len seq sysid compid msgid payload crc.
  std::vector<std::uint8_t> v1 = {mv::kMagicV1, 9, 0, 1, 1, 0, 0, 0, 6, 0, 2, 12, 157, 4, 3};
  std::uint16_t crc = mv::crc_accumulate(mv::kCrcInit, std::span<const std::uint8_t>(v1).subspan(1));
  crc = mv::crc_accumulate(crc, mv::Heartbeat::kCrcExtra);
  v1.push_back(static_cast<std::uint8_t>(crc));
  v1.push_back(static_cast<std::uint8_t>(crc >> 8U));
  mv::FrameWriter w(1, 1);
  const auto v2 = frame_of(px4_heartbeat(), w);
  std::vector<std::uint8_t> in = v1;
  in.insert(in.end(), v2.begin(), v2.end());
  mv::Parser p;
  const Parsed got = parse_all(p, in);
  EXPECT_EQ(got.drops, std::vector<mv::DropReason>{mv::DropReason::kMavlink1});
  EXPECT_EQ(got.frames.size(), 1U);
}

TEST(MavlinkParser, GivenADatagramEndingInsideAFrame_WhenItEnds_ThenThePartialFrameIsCountedAsTruncated) {
  mv::FrameWriter w(1, 1);
  const auto f = frame_of(px4_heartbeat(), w);
  mv::Parser p;
  Parsed got = parse_all(p, std::span<const std::uint8_t>(f).first(f.size() - 3));
  EXPECT_EQ(got.drops, std::vector<mv::DropReason>{mv::DropReason::kTruncated});
  got = parse_all(p, std::span<const std::uint8_t>(f).last(3));  // the rest alone is noise
  EXPECT_TRUE(got.frames.empty());
  got = parse_all(p, f);
  EXPECT_EQ(got.frames.size(), 1U);
  EXPECT_EQ(p.counters().drops(mv::DropReason::kTruncated), 1U);
}

TEST(MavlinkParser, GivenTwoPeersWithLostFrames_WhenParsed_ThenGapsAreCountedPerSysidAndCompid) {
  mv::FrameWriter a(1, 1);
  mv::FrameWriter b(1, 100);
  std::vector<std::uint8_t> in;
  const auto add = [&in](const std::vector<std::uint8_t>& f) { in.insert(in.end(), f.begin(), f.end()); };
  add(frame_of(px4_heartbeat(), a));  // a: 0
  add(frame_of(px4_heartbeat(), b));  // b: 0
  add(frame_of(px4_heartbeat(), a));  // a: 1
  a.set_next_seq(5);
  add(frame_of(px4_heartbeat(), a));  // a: 5 (2, 3, 4 lost)
  b.set_next_seq(255);
  add(frame_of(px4_heartbeat(), b));  // b: 255 (1 .. 254 lost)
  add(frame_of(px4_heartbeat(), b));  // b: 0 (wraps, none lost)
  mv::Parser p;
  const Parsed got = parse_all(p, in);
  ASSERT_EQ(got.frames.size(), 6U);
  ASSERT_EQ(p.peers().size(), 2U);
  EXPECT_EQ(p.peers()[0].compid, 1U);
  EXPECT_EQ(p.peers()[0].lost, 3U);
  EXPECT_EQ(p.peers()[0].frames, 3U);
  EXPECT_EQ(p.peers()[1].compid, 100U);
  EXPECT_EQ(p.peers()[1].lost, 254U);
  EXPECT_EQ(p.counters().seq_lost, 257U);
}

TEST(MavlinkParser, GivenAWarmParser_WhenParsingFramesAndEveryKindOfDrop_ThenNothingIsAllocated) {
  mv::FrameWriter w(1, 1);
  w.set_signing(key_of(1), 0);
  std::vector<std::uint8_t> in;
  const auto add = [&in](const std::vector<std::uint8_t>& f) { in.insert(in.end(), f.begin(), f.end()); };
  add(frame_of(px4_heartbeat(), w, 10));
  add(frame_of(mv::Odometry{}, w, 11));
  auto bad = frame_of(px4_heartbeat(), w, 12);
  bad[11] ^= 1U;
  add(bad);
  mv::Parser p;
  p.set_signing_key(key_of(1));
  mv::Frame f;
  std::span<const std::uint8_t> warm(in);
  while (p.parse(warm, f) != mv::ParseEvent::kNeedMore) {
  }
  w.clear_signing();
  add(frame_of(mv::Odometry{}, w));  // unsigned, so it is accepted every round
  int frames = 0;
  saflip::test::AllocGuard guard;
  for (int k = 0; k < 100; ++k) {
    std::span<const std::uint8_t> s(in);
    mv::ParseEvent ev{};
    while ((ev = p.parse(s, f)) != mv::ParseEvent::kNeedMore) {
      frames += ev == mv::ParseEvent::kFrame ? 1 : 0;
    }
    p.end_of_datagram();
  }
  const auto stats = guard.stop();
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(stats));
  // Each round: the signed frames are verified (SHA-256) and dropped as replays, the corrupted
  // one resynchronised, the unsigned ODOMETRY accepted.
  EXPECT_EQ(frames, 100);
  EXPECT_EQ(p.counters().drops(mv::DropReason::kReplayedSignature), 200U);
}
