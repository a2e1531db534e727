// Velodyne codec and scan assembly on synthetic packets made by the encoder: round trips in every
// return mode, lost and reordered packets, malformed fields, position packets, no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "saflip/test/alloc_guard.hpp"
#include "saflip/velodyne/velodyne_encoder.hpp"
#include "saflip/velodyne/velodyne_packet.hpp"
#include "saflip/velodyne/velodyne_position.hpp"
#include "saflip/velodyne/velodyne_scan.hpp"

namespace v = saflip::drivers::velodyne;
using saflip::hal::LidarDrop;
using Bytes = std::array<std::uint8_t, v::kPacketBytes>;

namespace {

struct Stream {
  std::vector<Bytes> packets;
  std::vector<float> first;   // ranges per packet, column-major ring order (last return in dual)
  std::vector<float> second;  // dual: strongest return
  std::vector<std::uint32_t> timestamps_us;
};

// `count` consecutive packets from azimuth az0, with random ranges (about 10 % no return).
Stream make_stream(const v::EncoderConfig& cfg, std::size_t count, double az0_cdeg, std::uint32_t seed = 7) {
  Stream s;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> range(0.5F, 120.0F);
  std::uniform_int_distribution<int> refl(0, 255);
  const std::size_t n = v::columns_per_packet(cfg.mode) * v::kLasers;
  std::vector<std::uint8_t> in1(n), in2(n);
  for (std::size_t k = 0; k < count; ++k) {
    std::vector<float> r1(n), r2(n);
    for (std::size_t i = 0; i < n; ++i) {
      r1[i] = rng() % 10 == 0 ? 0.0F : range(rng);
      r2[i] = rng() % 10 == 0 ? 0.0F : range(rng);
      in1[i] = static_cast<std::uint8_t>(refl(rng));
      in2[i] = static_cast<std::uint8_t>(refl(rng));
    }
    const auto ts =
        static_cast<std::uint32_t>(std::lround(1'000'000.0 + static_cast<double>(k) * v::packet_period_us(cfg.mode)));
    Bytes b{};
    EXPECT_TRUE(v::encode_ranges(cfg, ts, az0_cdeg + static_cast<double>(k) * v::azimuth_step_per_packet_cdeg(cfg), r1,
                                 in1, r2, in2, b));
    s.packets.push_back(b);
    s.first.insert(s.first.end(), r1.begin(), r1.end());
    s.second.insert(s.second.end(), r2.begin(), r2.end());
    s.timestamps_us.push_back(ts);
  }
  return s;
}

struct Collected {
  std::vector<saflip::hal::LidarScan> scans;
};

// Decodes and assembles every packet (skipping the indices in `skip`), keeping copies of the scans.
Collected assemble(v::ScanAssembler& a, const std::vector<Bytes>& packets, v::Model model,
                   const std::vector<std::size_t>& skip = {}) {
  Collected out;
  auto keep = [&] {
    saflip::hal::LidarScan copy;
    copy.init(16, a.max_columns());
    EXPECT_TRUE(copy.copy_from(a.completed()));
    out.scans.push_back(std::move(copy));
  };
  for (std::size_t k = 0; k < packets.size(); ++k) {
    if (std::find(skip.begin(), skip.end(), k) != skip.end()) {
      continue;
    }
    v::Packet p;
    LidarDrop why{};
    EXPECT_TRUE(v::decode_packet(packets[k], model, p, why)) << "packet " << k;
    if (a.add(p, static_cast<std::int64_t>(k))) {
      keep();
    }
  }
  if (a.flush()) {
    keep();
  }
  return out;
}

void expect_ranges(const saflip::hal::LidarScan& s, const std::vector<float>& want, std::size_t first_column,
                   std::size_t columns) {
  ASSERT_GE(s.columns(), first_column + columns);
  for (std::size_t c = 0; c < columns; ++c) {
    for (std::uint32_t r = 0; r < 16; ++r) {
      const float w = want[c * 16 + r];
      const std::size_t i = s.index(r, static_cast<std::uint32_t>(first_column + c));
      if (w == 0.0F) {
        EXPECT_EQ(s.valid()[i], 0);
        EXPECT_TRUE(std::isnan(s.xyz_m()[i].x()));
      } else {
        ASSERT_EQ(s.valid()[i], 1) << "column " << c << " ring " << r;
        EXPECT_NEAR(s.range_m()[i], w, 0.001F + 1e-5F);  // 2 mm resolution, rounded
      }
    }
  }
}

}  // namespace

TEST(VelodyneCodec, GivenStrongestModePackets_WhenEncodedDecodedAndAssembled_ThenRangesRoundTripTo1mm) {
  const v::EncoderConfig cfg{v::Model::kVlp16, v::ReturnMode::kStrongest, 600.0, 0x22};
  const Stream s = make_stream(cfg, 10, 1000.0);
  v::ScanAssembler a;
  ASSERT_TRUE(a.init({v::Model::kVlp16}));
  const Collected c = assemble(a, s.packets, v::Model::kVlp16);
  ASSERT_EQ(c.scans.size(), 1U);
  EXPECT_FALSE(c.scans[0].meta.complete);  // flushed, never saw a wrap
  EXPECT_EQ(c.scans[0].columns(), 240U);
  EXPECT_EQ(c.scans[0].meta.packets_used, 10U);
  expect_ranges(c.scans[0], s.first, 0, 240);
  EXPECT_NEAR(a.rpm(), 600.0, 3.0);
}

TEST(VelodyneCodec, GivenDecodedPoints_WhenAzimuthRecovered_ThenItMatchesFiringTimeAndRing0IsLowest) {
  const v::EncoderConfig cfg{v::Model::kVlp16, v::ReturnMode::kStrongest, 600.0, 0x22};
  const Stream s = make_stream(cfg, 2, 9000.0);
  v::ScanAssembler a;
  ASSERT_TRUE(a.init({v::Model::kVlp16}));
  const Collected c = assemble(a, s.packets, v::Model::kVlp16);
  const auto& scan = c.scans.at(0);
  const double cdeg_per_ns = 600.0 / 60.0 * 36000.0 * 1e-9;
  for (std::uint32_t col = 0; col < 48; ++col) {
    for (std::uint32_t ring = 0; ring < 16; ++ring) {
      const std::size_t i = scan.index(ring, col);
      if (scan.valid()[i] == 0) {
        continue;
      }
      const Eigen::Vector3f p = scan.xyz_m()[i];
      // x = r cos(w) cos(a), y = -r cos(w) sin(a): the azimuth runs clockwise seen from above.
      double az = static_cast<double>(std::atan2(-p.y(), p.x())) * 18000.0 / std::numbers::pi;
      if (az < 0) {
        az += 36000.0;
      }
      const std::uint32_t laser = v::laser_of_ring(v::Model::kVlp16)[ring];
      const std::uint32_t pkt = col / 24;
      const std::uint32_t block = (col % 24) / 2;
      const std::uint32_t t_ns = v::firing_offset_ns(block, col % 2, laser);
      const double want = 9000.0 + pkt * v::azimuth_step_per_packet_cdeg(cfg) + cdeg_per_ns * t_ns;
      EXPECT_NEAR(az, want, 5.0) << "col " << col << " ring " << ring;  // 0.05 deg
      // Elevation: ring 0 is -15 deg, ring 15 is +15 deg, 2 deg apart.
      const double elev = std::asin(static_cast<double>(p.z() / p.norm())) * 180.0 / std::numbers::pi;
      EXPECT_NEAR(elev, -15.0 + 2.0 * ring, 1e-3);
    }
  }
  // Time offsets: ring order inside a column follows the firing order of the lasers.
  EXPECT_EQ(scan.t_offset_ns()[scan.index(0, 0)], 0U);                   // laser 0 fires first
  EXPECT_EQ(scan.t_offset_ns()[scan.index(8, 0)], v::kLaserSpacingNs);   // laser 1 = ring 8
  EXPECT_EQ(scan.t_offset_ns()[scan.index(0, 1)], v::kFiringSpacingNs);  // second firing sequence
}

TEST(VelodyneCodec, GivenDualModePackets_WhenPickingEachReturn_ThenTheChosenReturnRoundTrips) {
  const v::EncoderConfig cfg{v::Model::kVlp16, v::ReturnMode::kDual, 600.0, 0x22};
  const Stream s = make_stream(cfg, 8, 500.0);
  for (const v::DualPick pick : {v::DualPick::kLast, v::DualPick::kStrongest}) {
    v::ScanConfig sc{v::Model::kVlp16};
    sc.dual_pick = pick;
    v::ScanAssembler a;
    ASSERT_TRUE(a.init(sc));
    const Collected c = assemble(a, s.packets, v::Model::kVlp16);
    ASSERT_EQ(c.scans.size(), 1U);
    EXPECT_EQ(c.scans[0].columns(), 96U);      // 12 columns per dual packet
    EXPECT_EQ(a.counters().lost_packets, 0U);  // 663.552 us steps are not gaps in dual mode
    expect_ranges(c.scans[0], pick == v::DualPick::kLast ? s.first : s.second, 0, 96);
    EXPECT_NEAR(a.rpm(), 600.0, 6.0);
  }
}

TEST(VelodyneCodec, GivenHiResModel_WhenRoundTripped_ThenRingsFollowTheHiResAngles) {
  const v::EncoderConfig cfg{v::Model::kVlp16HiRes, v::ReturnMode::kLast, 300.0, 0x24};
  const Stream s = make_stream(cfg, 4, 20000.0);
  v::ScanAssembler a;
  ASSERT_TRUE(a.init({v::Model::kVlp16HiRes}));
  const Collected c = assemble(a, s.packets, v::Model::kVlp16HiRes);
  ASSERT_EQ(c.scans.size(), 1U);
  expect_ranges(c.scans[0], s.first, 0, 96);
  const auto& scan = c.scans[0];
  for (std::uint32_t ring = 1; ring < 16; ++ring) {
    EXPECT_LT(v::model_info(v::Model::kVlp16HiRes).vertical_deg[v::laser_of_ring(v::Model::kVlp16HiRes)[ring - 1]],
              v::model_info(v::Model::kVlp16HiRes).vertical_deg[v::laser_of_ring(v::Model::kVlp16HiRes)[ring]]);
  }
  // A Hi-Res packet is not a VLP-16 one.
  v::Packet p;
  LidarDrop why{};
  EXPECT_FALSE(v::decode_packet(s.packets[0], v::Model::kVlp16, p, why));
  EXPECT_EQ(why, LidarDrop::kWrongModel);
  EXPECT_GT(scan.valid_count(), 0U);
}

TEST(VelodyneCodec, GivenSeveralRevolutions_WhenAssembled_ThenScansCutAtTheWrapAndMiddleOnesAreComplete) {
  const v::EncoderConfig cfg{v::Model::kVlp16, v::ReturnMode::kStrongest, 600.0, 0x22};
  const Stream s = make_stream(cfg, 200, 30000.0);  // wraps after packets 12.6, 87.9, 163.3
  v::ScanAssembler a;
  ASSERT_TRUE(a.init({v::Model::kVlp16}));
  const Collected c = assemble(a, s.packets, v::Model::kVlp16);
  ASSERT_EQ(c.scans.size(), 4U);  // head, 2 full turns, tail
  EXPECT_FALSE(c.scans[0].meta.complete);
  EXPECT_TRUE(c.scans[1].meta.complete);
  EXPECT_TRUE(c.scans[2].meta.complete);
  EXPECT_FALSE(c.scans[3].meta.complete);
  std::uint32_t total = 0;
  for (std::size_t k = 0; k < c.scans.size(); ++k) {
    total += c.scans[k].columns();
    EXPECT_EQ(c.scans[k].meta.sequence, k);
  }
  EXPECT_EQ(total, 200U * 24U);  // every column lands in exactly one scan
  for (std::size_t k = 1; k <= 2; ++k) {
    EXPECT_NEAR(c.scans[k].columns(), 1808.4, 2.0);
    EXPECT_EQ(c.scans[k].meta.lost_packets, 0U);
    EXPECT_NEAR(static_cast<double>(c.scans[k].t_offset_ns()[c.scans[k].size() - 1]), 100e6, 0.2e6);
  }
  EXPECT_EQ(a.counters().scans_complete, 2U);
  EXPECT_EQ(a.counters().scans_partial, 2U);
}

TEST(VelodyneCodec, GivenALostPacket_WhenAssembled_ThenItsColumnsAreInvalidAndCounted) {
  const v::EncoderConfig cfg{v::Model::kVlp16, v::ReturnMode::kStrongest, 600.0, 0x22};
  const Stream s = make_stream(cfg, 10, 1000.0);
  v::ScanAssembler a;
  ASSERT_TRUE(a.init({v::Model::kVlp16}));
  const Collected c = assemble(a, s.packets, v::Model::kVlp16, {4, 5});
  ASSERT_EQ(c.scans.size(), 1U);
  const auto& scan = c.scans[0];
  EXPECT_EQ(scan.columns(), 240U);  // the grid keeps its shape
  EXPECT_EQ(scan.meta.lost_packets, 2U);
  EXPECT_EQ(scan.meta.lost_columns, 48U);
  EXPECT_EQ(a.counters().lost_packets, 2U);
  for (std::uint32_t col = 96; col < 144; ++col) {
    for (std::uint32_t r = 0; r < 16; ++r) {
      EXPECT_EQ(scan.valid()[scan.index(r, col)], 0);
      EXPECT_TRUE(std::isnan(scan.xyz_m()[scan.index(r, col)].y()));
    }
  }
  expect_ranges(scan, std::vector<float>(s.first.begin() + std::ptrdiff_t{144} * 16, s.first.end()), 144, 96);
}

TEST(VelodyneCodec, GivenAStoppedRotor_WhenColumnsOutgrowTheBuffer_ThenPartialScansAreEmittedAndCounted) {
  const v::EncoderConfig cfg{v::Model::kVlp16, v::ReturnMode::kStrongest, 0.0, 0x22};  // azimuth never moves
  const Stream s = make_stream(cfg, 400, 9000.0);
  v::ScanAssembler a;
  ASSERT_TRUE(a.init({v::Model::kVlp16}));
  const Collected c = assemble(a, s.packets, v::Model::kVlp16);
  ASSERT_GE(c.scans.size(), 3U);  // 400 x 24 columns against a buffer of one 300 rpm turn
  for (const auto& scan : c.scans) {
    EXPECT_FALSE(scan.meta.complete);
    EXPECT_LE(scan.columns(), a.max_columns());
  }
  EXPECT_EQ(c.scans[0].columns(), a.max_columns());
  EXPECT_EQ(a.counters().dropped(LidarDrop::kColumnOverflow), c.scans.size() - 1);
  std::size_t total = 0;
  for (const auto& scan : c.scans) {
    total += scan.columns();
  }
  EXPECT_EQ(total, 400U * 24U);  // nothing dropped, only cut
}

TEST(VelodyneCodec, GivenRepeatedOrOlderPackets_WhenAdded_ThenTheyAreDroppedAsOutOfOrder) {
  const v::EncoderConfig cfg{v::Model::kVlp16, v::ReturnMode::kStrongest, 600.0, 0x22};
  const Stream s = make_stream(cfg, 3, 1000.0);
  v::ScanAssembler a;
  ASSERT_TRUE(a.init({v::Model::kVlp16}));
  const std::vector<Bytes> order = {s.packets[0], s.packets[1], s.packets[1], s.packets[0], s.packets[2]};
  const Collected c = assemble(a, order, v::Model::kVlp16);
  EXPECT_EQ(a.counters().dropped(LidarDrop::kOutOfOrder), 2U);
  ASSERT_EQ(c.scans.size(), 1U);
  EXPECT_EQ(c.scans[0].columns(), 72U);
}

TEST(VelodyneCodec, GivenCorruptedFields_WhenDecoded_ThenEachIsRejectedWithItsReason) {
  const v::EncoderConfig cfg{v::Model::kVlp16, v::ReturnMode::kStrongest, 600.0, 0x22};
  const Bytes good = make_stream(cfg, 1, 1000.0).packets[0];
  v::Packet p;
  LidarDrop why{};
  auto reject = [&](Bytes b) {
    why = LidarDrop::kCount;
    EXPECT_FALSE(v::decode_packet(b, v::Model::kVlp16, p, why));
    return why;
  };
  Bytes b = good;
  b[500] = 0x00;  // block 5 flag
  EXPECT_EQ(reject(b), LidarDrop::kBadMarker);
  b = good;
  b[302] = 0xA1;
  b[303] = 0x8C;  // azimuth 36001
  EXPECT_EQ(reject(b), LidarDrop::kBadField);
  b = good;
  b[1204] = 0x40;
  EXPECT_EQ(reject(b), LidarDrop::kBadReturnMode);
  b = good;
  b[1205] = 0x28;  // VLP-32C
  EXPECT_EQ(reject(b), LidarDrop::kWrongModel);
  b = good;
  b[1203] = 0xFF;  // timestamp beyond one hour
  EXPECT_EQ(reject(b), LidarDrop::kBadField);
  EXPECT_FALSE(v::decode_packet(std::span<const std::uint8_t>(good.data(), 1205), v::Model::kVlp16, p, why));
  EXPECT_EQ(why, LidarDrop::kWrongSize);
  b = good;
  b[302] = 0xA0;
  b[303] = 0x8C;  // azimuth 36000: real firmware sends it for 0
  ASSERT_TRUE(v::decode_packet(b, v::Model::kVlp16, p, why));
  EXPECT_EQ(p.blocks[3].azimuth_cdeg, 0);
}

TEST(VelodyneCodec, GivenPositionPacket_WhenRoundTripped_ThenTimestampPpsAndNmeaSurvive) {
  v::PositionPacket in;
  in.timestamp_us = 1234567;
  in.pps = v::PpsStatus::kLocked;
  const std::string nmea = "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A";
  std::copy(nmea.begin(), nmea.end(), in.nmea.begin());
  in.nmea_length = static_cast<std::uint8_t>(nmea.size());
  std::array<std::uint8_t, v::kPositionPacketBytes> bytes{};
  v::encode_position_packet(in, bytes);
  EXPECT_EQ(bytes[0xCA], 2);
  v::PositionPacket out;
  LidarDrop why{};
  ASSERT_TRUE(v::decode_position_packet(bytes, out, why));
  EXPECT_EQ(out.timestamp_us, 1234567U);
  EXPECT_EQ(out.pps, v::PpsStatus::kLocked);
  EXPECT_EQ(out.nmea_sentence(), nmea);
  bytes[0xCE] = 'X';
  EXPECT_FALSE(v::decode_position_packet(bytes, out, why));
  EXPECT_EQ(why, LidarDrop::kBadField);
  bytes[0xCE] = '$';
  bytes[0xCA] = 4;
  EXPECT_FALSE(v::decode_position_packet(bytes, out, why));
  EXPECT_FALSE(v::decode_position_packet(std::span<const std::uint8_t>(bytes.data(), 511), out, why));
  EXPECT_EQ(why, LidarDrop::kWrongSize);
}

TEST(VelodyneCodec, GivenWarmAssembler_WhenDecodingAndAssemblingAcrossAWrap_ThenNothingIsAllocated) {
  const v::EncoderConfig cfg{v::Model::kVlp16, v::ReturnMode::kStrongest, 600.0, 0x22};
  const Stream s = make_stream(cfg, 300, 0.0);
  v::ScanAssembler a;
  ASSERT_TRUE(a.init({v::Model::kVlp16}));
  v::Packet p;
  LidarDrop why{};
  std::uint32_t finished = 0;
  auto feed = [&](std::size_t from, std::size_t to) {
    for (std::size_t k = from; k < to; ++k) {
      if (v::decode_packet(s.packets[k], v::Model::kVlp16, p, why) && a.add(p, 0)) {
        ++finished;
      }
    }
  };
  feed(0, 150);  // warm up: both scan buffers used once
  const std::uint32_t before = finished;
  saflip::test::AllocGuard guard;
  feed(150, 300);
  const auto stats = guard.stop();
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(stats));
  EXPECT_GE(finished - before, 1U);  // a scan completed inside the guarded run
}
