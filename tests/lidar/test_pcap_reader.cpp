// pcap and raw readers on synthetic captures: byte orders and timestamp resolutions, VLAN tags,
// IPv4 fragments (out of order, overlapping), checksums, truncation, and no allocation.
#include <gtest/gtest.h>

#include <numeric>
#include <vector>

#include "saflip/pcap/pcap_reader.hpp"
#include "saflip/test/alloc_guard.hpp"

namespace pc = saflip::drivers::pcap;
using Bytes = std::vector<std::uint8_t>;

namespace {

void put32(Bytes& b, std::uint32_t v, bool be) {
  for (int i = 0; i < 4; ++i) {
    b.push_back(static_cast<std::uint8_t>(be ? v >> (24 - 8 * i) : v >> (8 * i)));
  }
}
void put16(Bytes& b, std::uint16_t v, bool be) {
  b.push_back(static_cast<std::uint8_t>(be ? v >> 8 : v));
  b.push_back(static_cast<std::uint8_t>(be ? v : v >> 8));
}
void set_be16(Bytes& b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<std::uint8_t>(v >> 8);
  b[at + 1] = static_cast<std::uint8_t>(v);
}

struct PcapBuilder {
  bool be = false;
  bool ns = false;
  Bytes file;
  explicit PcapBuilder(bool big_endian = false, bool nanosecond = false, std::uint32_t link = 1)
      : be(big_endian), ns(nanosecond) {
    put32(file, nanosecond ? 0xA1B23C4DU : 0xA1B2C3D4U, be);
    put16(file, 2, be);
    put16(file, 4, be);
    put32(file, 0, be);
    put32(file, 0, be);
    put32(file, 65535, be);
    put32(file, link, be);
  }
  void record(const Bytes& frame, std::uint32_t sec = 100, std::uint32_t frac = 5, std::int64_t orig = -1) {
    put32(file, sec, be);
    put32(file, frac, be);
    put32(file, static_cast<std::uint32_t>(frame.size()), be);
    put32(file, orig < 0 ? static_cast<std::uint32_t>(frame.size()) : static_cast<std::uint32_t>(orig), be);
    file.insert(file.end(), frame.begin(), frame.end());
  }
};

std::uint16_t inet_checksum(const std::uint8_t* p, std::size_t n, std::uint32_t acc = 0) {
  for (std::size_t i = 0; i + 1 < n; i += 2) {
    acc += static_cast<std::uint32_t>((p[i] << 8) | p[i + 1]);
  }
  if (n % 2 != 0) {
    acc += static_cast<std::uint32_t>(p[n - 1] << 8);
  }
  while ((acc >> 16) != 0) {
    acc = (acc & 0xFFFF) + (acc >> 16);
  }
  return static_cast<std::uint16_t>(~acc);
}

constexpr std::uint32_t kSrc = 0x0A000002;  // 10.0.0.2
constexpr std::uint32_t kDst = 0x0A000001;

// A UDP datagram (header + payload) with a valid checksum.
Bytes udp(std::uint16_t sport, std::uint16_t dport, const Bytes& payload, bool with_checksum = true) {
  Bytes u;
  put16(u, sport, true);
  put16(u, dport, true);
  put16(u, static_cast<std::uint16_t>(8 + payload.size()), true);
  put16(u, 0, true);
  u.insert(u.end(), payload.begin(), payload.end());
  if (with_checksum) {
    const std::uint32_t pseudo =
        (kSrc >> 16) + (kSrc & 0xFFFF) + (kDst >> 16) + (kDst & 0xFFFF) + 17 + static_cast<std::uint32_t>(u.size());
    std::uint16_t c = inet_checksum(u.data(), u.size(), pseudo);
    set_be16(u, 6, c == 0 ? 0xFFFF : c);
  }
  return u;
}

// Ethernet + IPv4 around `ip_payload`; `frag_units` / `more` set the fragment fields.
Bytes frame(const Bytes& ip_payload, std::uint16_t id = 1, std::uint16_t frag_units = 0, bool more = false,
            std::uint8_t proto = 17, bool vlan = false) {
  Bytes f(12, 0xAA);
  if (vlan) {
    put16(f, 0x8100, true);
    put16(f, 5, true);
  }
  put16(f, 0x0800, true);
  const std::size_t ip = f.size();
  Bytes h = {0x45, 0};
  put16(h, static_cast<std::uint16_t>(20 + ip_payload.size()), true);
  put16(h, id, true);
  put16(h, static_cast<std::uint16_t>((more ? 0x2000 : 0) | frag_units), true);
  h.push_back(64);
  h.push_back(proto);
  put16(h, 0, true);
  put32(h, kSrc, true);
  put32(h, kDst, true);
  set_be16(h, 10, inet_checksum(h.data(), 20));
  f.insert(f.end(), h.begin(), h.end());
  f.insert(f.end(), ip_payload.begin(), ip_payload.end());
  (void)ip;
  return f;
}

Bytes pattern(std::size_t n) {
  Bytes b(n);
  std::iota(b.begin(), b.end(), std::uint8_t{3});
  return b;
}

std::vector<Bytes> read_all(const Bytes& file, pc::PcapReader& r, pc::ReadResult& last) {
  std::vector<Bytes> out;
  EXPECT_TRUE(r.open(file)) << pc::to_string(r.error());
  pc::Datagram d;
  while ((last = r.next(d)) == pc::ReadResult::kDatagram) {
    out.emplace_back(d.payload.begin(), d.payload.end());
  }
  return out;
}

}  // namespace

TEST(PcapReader, GivenBigEndianNanosecondCapture_WhenRead_ThenPortsPayloadAndTimestampAreDecoded) {
  PcapBuilder b(true, true);
  b.record(frame(udp(50000, 2368, pattern(100))), 7, 123456789);
  pc::PcapReader r;
  ASSERT_TRUE(r.open(b.file));
  pc::Datagram d;
  ASSERT_EQ(r.next(d), pc::ReadResult::kDatagram);
  EXPECT_EQ(d.src_port, 50000);
  EXPECT_EQ(d.dst_port, 2368);
  EXPECT_EQ(d.src_ip, kSrc);
  EXPECT_EQ(d.t_ns, 7'123'456'789LL);
  EXPECT_EQ(Bytes(d.payload.begin(), d.payload.end()), pattern(100));
  EXPECT_EQ(r.next(d), pc::ReadResult::kEnd);
}

TEST(PcapReader, GivenVlanTaggedAndOtherTraffic_WhenRead_ThenOnlyUdpComesOutAndTheRestIsCounted) {
  PcapBuilder b;
  b.record(frame(udp(1, 2, pattern(10)), 1, 0, false, 17, true));
  b.record(frame(pattern(40), 2, 0, false, 6));  // TCP
  Bytes arp(42, 0);
  arp[12] = 0x08;
  arp[13] = 0x06;
  b.record(arp);
  Bytes bad = frame(udp(1, 2, pattern(10)));
  bad[14 + 10] ^= 0xFF;  // IP header checksum
  b.record(bad);
  Bytes bad_udp = frame(udp(1, 2, pattern(10)));
  bad_udp.back() ^= 0x01;  // payload no longer matches the UDP checksum
  b.record(bad_udp);
  b.record(frame(udp(1, 2, pattern(10), false)));  // checksum 0: not computed, accepted
  pc::PcapReader r;
  pc::ReadResult last{};
  const auto got = read_all(b.file, r, last);
  EXPECT_EQ(last, pc::ReadResult::kEnd);
  EXPECT_EQ(got.size(), 2U);
  EXPECT_EQ(r.counters().not_udp, 1U);
  EXPECT_EQ(r.counters().not_ipv4, 1U);
  EXPECT_EQ(r.counters().bad_ip_header, 1U);
  EXPECT_EQ(r.counters().udp_checksum_errors, 1U);
  EXPECT_EQ(r.counters().records, 6U);
}

TEST(PcapReader, GivenATruncatedRecord_WhenRead_ThenTheReaderStopsWithItsOffset) {
  PcapBuilder b;
  b.record(frame(udp(1, 2, pattern(10))));
  const std::size_t second = b.file.size();
  b.record(frame(udp(1, 2, pattern(10))));
  b.file.resize(b.file.size() - 3);
  pc::PcapReader r;
  pc::ReadResult last{};
  const auto got = read_all(b.file, r, last);
  EXPECT_EQ(got.size(), 1U);
  EXPECT_EQ(last, pc::ReadResult::kError);
  EXPECT_EQ(r.error(), pc::PcapError::kTruncatedRecord);
  EXPECT_EQ(r.error_offset(), second);
  // A file cut inside a record header is truncated too.
  b.file.resize(second + 10);
  EXPECT_EQ(read_all(b.file, r, last).size(), 1U);
  EXPECT_EQ(r.error(), pc::PcapError::kTruncatedRecord);
}

TEST(PcapReader, GivenNotAClassicPcap_WhenOpened_ThenTheReasonIsReported) {
  pc::PcapReader r;
  Bytes pcapng = {0x0A, 0x0D, 0x0D, 0x0A};
  pcapng.resize(64, 0);
  EXPECT_FALSE(r.open(pcapng));
  EXPECT_EQ(r.error(), pc::PcapError::kBadMagic);
  EXPECT_FALSE(r.open(Bytes(10, 0)));
  EXPECT_EQ(r.error(), pc::PcapError::kTruncatedHeader);
  PcapBuilder wifi(false, false, 105);
  EXPECT_FALSE(r.open(wifi.file));
  EXPECT_EQ(r.error(), pc::PcapError::kUnsupportedLinkType);
}

TEST(PcapReader, GivenFragmentsOutOfOrderWithAnOverlap_WhenRead_ThenTheDatagramIsReassembled) {
  const Bytes dgram = udp(7502, 7502, pattern(4000));
  // Fragments of 1480 bytes (185 units): send the last first, then the middle twice.
  const Bytes f0(dgram.begin(), dgram.begin() + 1480);
  const Bytes f1(dgram.begin() + 1480, dgram.begin() + 2960);
  const Bytes f2(dgram.begin() + 2960, dgram.end());
  PcapBuilder b;
  b.record(frame(f2, 9, 370, false));
  b.record(frame(f1, 9, 185, true));
  b.record(frame(f1, 9, 185, true));
  b.record(frame(f0, 9, 0, true));
  pc::PcapReader r;
  pc::ReadResult last{};
  const auto got = read_all(b.file, r, last);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0], pattern(4000));
  EXPECT_EQ(r.counters().fragments, 4U);
  EXPECT_EQ(r.counters().fragment_overlaps, 1U);
  EXPECT_EQ(r.counters().reassembled, 1U);
}

TEST(PcapReader, GivenAMissingFragment_WhenRead_ThenNothingComesOut) {
  const Bytes dgram = udp(7502, 7502, pattern(3000));
  PcapBuilder b;
  b.record(frame(Bytes(dgram.begin(), dgram.begin() + 1480), 4, 0, true));
  b.record(frame(Bytes(dgram.begin() + 2960, dgram.end()), 4, 370, false));
  pc::PcapReader r;
  pc::ReadResult last{};
  EXPECT_TRUE(read_all(b.file, r, last).empty());
  EXPECT_EQ(last, pc::ReadResult::kEnd);
  EXPECT_EQ(r.counters().fragments, 2U);
}

TEST(PcapReader, GivenSnaplenCutFrame_WhenRead_ThenItIsCountedAsTruncated) {
  const Bytes full = frame(udp(1, 2, pattern(1206)));
  PcapBuilder b;
  b.record(Bytes(full.begin(), full.begin() + 200), 1, 1, static_cast<std::int64_t>(full.size()));
  pc::PcapReader r;
  pc::ReadResult last{};
  EXPECT_TRUE(read_all(b.file, r, last).empty());
  EXPECT_EQ(r.counters().truncated_frames, 1U);
}

TEST(PcapReader, GivenAnOpenReader_WhenReadingDatagramsAndFragments_ThenNothingIsAllocated) {
  const Bytes dgram = udp(7502, 7502, pattern(3000));
  PcapBuilder b;
  for (int k = 0; k < 4; ++k) {
    b.record(frame(udp(1, 2368, pattern(1206)), static_cast<std::uint16_t>(100 + k)));
    b.record(frame(Bytes(dgram.begin(), dgram.begin() + 1480), static_cast<std::uint16_t>(k), 0, true));
    b.record(frame(Bytes(dgram.begin() + 1480, dgram.end()), static_cast<std::uint16_t>(k), 185, false));
  }
  pc::PcapReader r;
  ASSERT_TRUE(r.open(b.file));
  pc::Datagram d;
  ASSERT_EQ(r.next(d), pc::ReadResult::kDatagram);  // warm-up
  int n = 0;
  saflip::test::AllocGuard guard;
  while (r.next(d) == pc::ReadResult::kDatagram) {
    ++n;
  }
  EXPECT_TRUE(saflip::test::no_alloc(guard.stop()));
  EXPECT_EQ(n, 7);
}

TEST(RawReader, GivenATrailingPartialRecord_WhenRead_ThenWholeRecordsComeOutThenAnError) {
  const Bytes file(1206 * 3 + 100, 1);
  pc::RawReader raw;
  raw.open(file, 1206);
  std::span<const std::uint8_t> p;
  int n = 0;
  pc::ReadResult res;
  while ((res = raw.next(p)) == pc::ReadResult::kDatagram) {
    EXPECT_EQ(p.size(), 1206U);
    ++n;
  }
  EXPECT_EQ(n, 3);
  EXPECT_EQ(res, pc::ReadResult::kError);
  EXPECT_EQ(raw.trailing_bytes(), 100U);
}
