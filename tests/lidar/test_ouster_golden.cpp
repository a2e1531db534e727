// Golden tests on real Ouster captures (../shared/data/lidar/ouster, SOURCES.md): packet sizes,
// frame and measurement ids, the metadata's beam count, IMU packets, plausible geometry, and IPv4
// fragment reassembly with a duplicated first fragment.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "capture.hpp"
#include "md5.hpp"
#include "saflip/ouster/ouster_metadata.hpp"
#include "saflip/ouster/ouster_scan.hpp"

namespace o = saflip::drivers::ouster;
using saflip::hal::LidarDrop;
using saflip::test::lidar_data;
using saflip::test::load;

namespace {

o::SensorInfo metadata(const std::string& rel, o::MetadataNotes* notes = nullptr) {
  o::SensorInfo info;
  std::string err;
  EXPECT_TRUE(o::load_sensor_info(lidar_data(rel), info, err, notes)) << err;
  return info;
}

struct OusterRun {
  std::vector<std::uint16_t> frame_ids;        // per lidar packet
  std::vector<std::uint16_t> measurement_ids;  // per column
  std::vector<std::uint32_t> encoder_counts;
  std::vector<o::ImuPacket> imu;
  std::uint32_t lidar_packets = 0;
  std::size_t lidar_bytes = 0;
  std::vector<const saflip::hal::LidarScan*> scans;
  std::vector<std::size_t> valid_points;
  std::vector<bool> complete;
  std::vector<std::uint32_t> columns;
  float max_range_m = 0;
  saflip::hal::LidarCounters counters;
};

OusterRun run(const std::string& pcap, const o::SensorInfo& info) {
  OusterRun r;
  o::ScanAssembler asm_;
  const char* what = nullptr;
  EXPECT_TRUE(asm_.init(info, what)) << what;
  const auto file = load(lidar_data(pcap));
  auto take = [&](const saflip::hal::LidarScan& s) {
    r.valid_points.push_back(s.valid_count());
    r.complete.push_back(s.meta.complete);
    r.columns.push_back(s.columns());
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (s.valid()[i] != 0) {
        r.max_range_m = std::max(r.max_range_m, s.range_m()[i]);
        EXPECT_TRUE(std::isfinite(s.xyz_m()[i].x()));
      } else {
        EXPECT_TRUE(std::isnan(s.xyz_m()[i].z()));
      }
    }
  };
  saflip::test::for_each_datagram(file, [&](const saflip::drivers::pcap::Datagram& d) {
    if (d.dst_port == info.udp_port_lidar) {
      ++r.lidar_packets;
      r.lidar_bytes = d.payload.size();
      o::PacketView view;
      LidarDrop why{};
      if (view.bind(d.payload, asm_.format(), why)) {
        r.frame_ids.push_back(view.frame_id());
        for (std::uint32_t c = 0; c < 16; ++c) {
          r.measurement_ids.push_back(view.column(c).measurement_id);
          r.encoder_counts.push_back(view.column(c).encoder_count);
        }
      }
      if (asm_.add(d.payload, d.t_ns)) {
        take(asm_.completed());
      }
    } else if (d.dst_port == info.udp_port_imu) {
      o::ImuPacket imu;
      LidarDrop why{};
      EXPECT_TRUE(o::decode_imu_packet(d.payload, imu, why));
      r.imu.push_back(imu);
    }
  });
  if (asm_.flush()) {
    take(asm_.completed());
  }
  r.counters = asm_.counters();
  return r;
}

// `valid` = rings x 1024 minus the zero ranges counted in the capture by an independent script.
void expect_one_full_frame(const OusterRun& r, std::uint16_t frame, std::size_t valid) {
  EXPECT_EQ(r.lidar_packets, 64U);
  EXPECT_EQ(r.counters.packets_decoded, 64U);
  for (auto f : r.frame_ids) {
    EXPECT_EQ(f, frame);
  }
  ASSERT_EQ(r.measurement_ids.size(), 1024U);
  for (std::uint32_t i = 0; i < 1024; ++i) {
    EXPECT_EQ(r.measurement_ids[i], i);  // 0 .. 1023 in order, no gaps
  }
  ASSERT_EQ(r.complete.size(), 1U);
  EXPECT_TRUE(r.complete[0]);
  EXPECT_EQ(r.columns[0], 1024U);
  EXPECT_EQ(r.counters.lost_columns, 0U);
  EXPECT_EQ(r.counters.dropped(LidarDrop::kInvalidColumn), 0U);
  EXPECT_EQ(r.valid_points[0], valid);
}

}  // namespace

TEST(OusterGolden, GivenOs1_32Capture_WhenAssembled_ThenOneCompleteFrame638OfLegacyPackets) {
  o::MetadataNotes notes;
  const o::SensorInfo info = metadata("ouster/OS-1-32-G_v2.1.1_1024x10.json", &notes);
  EXPECT_EQ(info.pixels_per_column, 32U);
  EXPECT_EQ(info.columns_per_frame, 1024U);
  EXPECT_FALSE(notes.profile_named);
  EXPECT_EQ(info.profile, o::Profile::kLegacy);
  EXPECT_DOUBLE_EQ(info.lidar_origin_to_beam_origin_mm, 15.806);
  EXPECT_EQ(o::packet_format(info.profile, 32).packet_bytes, 6464U);
  const OusterRun r = run("ouster/OS-1-32-G_v2.1.1_1024x10.pcap", info);
  EXPECT_EQ(r.lidar_bytes, 6464U);
  expect_one_full_frame(r, 638, 32U * 1024U - 5458U);
  // Encoder counts: 88 ticks per column at 1024 columns, 90112 per turn.
  for (std::uint32_t i = 0; i < 1024; ++i) {
    EXPECT_EQ(r.encoder_counts[i], 88U * i);
  }
  EXPECT_LT(r.max_range_m, 205.0F);
}

TEST(OusterGolden, GivenOs1_64CaptureWithReducedMetadata_WhenAssembled_ThenFrame189AndElevenImuPackets) {
  const o::SensorInfo info = metadata("ouster/OS-1-64_sensor_config_reduced.json");
  EXPECT_EQ(info.pixels_per_column, 64U);
  const OusterRun r = run("ouster/OS-1-64_1024x10_fw20.pcap", info);
  EXPECT_EQ(r.lidar_bytes, 12608U);
  expect_one_full_frame(r, 189, 64U * 1024U - 48787U);
  ASSERT_EQ(r.imu.size(), 11U);
  for (std::size_t i = 0; i < r.imu.size(); ++i) {
    EXPECT_NEAR(r.imu[i].accel_g[2], 1.0F, 0.05F);  // at rest: gravity along z
    if (i > 0) {
      EXPECT_EQ(r.imu[i].system_ns - r.imu[i - 1].system_ns, 10'000'000U);  // 100 Hz
    }
  }
  EXPECT_EQ(r.imu[0].system_ns, 278215156970U);
}

TEST(OusterGolden, GivenOs2_128Rng19Capture_WhenAssembled_ThenFrame1259WithHeaderMatchingMetadata) {
  o::MetadataNotes notes;
  const o::SensorInfo info = metadata("ouster/OS-2-128-U1_v2.3.0_1024x10.json", &notes);
  EXPECT_EQ(info.profile, o::Profile::kRng19Rfl8Sig16Nir16);
  EXPECT_EQ(info.serial, 992210000957U);
  EXPECT_EQ(info.init_id, 5431293U);
  EXPECT_EQ(o::packet_format(info.profile, 128).packet_bytes, 24832U);
  const OusterRun r = run("ouster/OS-2-128-U1_v2.3.0_1024x10.pcap", info);
  EXPECT_EQ(r.lidar_bytes, 24832U);
  expect_one_full_frame(r, 1259, 128U * 1024U - 11390U);
  EXPECT_EQ(r.counters.dropped(LidarDrop::kWrongModel), 0U);  // serial and init id matched
  EXPECT_EQ(r.imu.size(), 10U);
  EXPECT_LT(r.max_range_m, 524.288F);
}

TEST(OusterGolden, GivenOs2_128Capture_WhenMetadataSaysLegacy_ThenEveryPacketIsWrongSize) {
  o::SensorInfo info = metadata("ouster/OS-2-128-U1_v2.3.0_1024x10.json");
  info.profile = o::Profile::kLegacy;
  const OusterRun r = run("ouster/OS-2-128-U1_v2.3.0_1024x10.pcap", info);
  EXPECT_EQ(r.counters.packets_decoded, 0U);
  EXPECT_EQ(r.counters.dropped(LidarDrop::kWrongSize), 64U);
  EXPECT_TRUE(r.complete.empty());
}

TEST(OusterGolden, GivenOs1_32Capture_WhenConvertedToXyz_ThenPointsMatchTheManualFormula) {
  const o::SensorInfo info = metadata("ouster/OS-1-32-G_v2.1.1_1024x10.json");
  o::ScanAssembler asm_;
  const char* what = nullptr;
  ASSERT_TRUE(asm_.init(info, what));
  // Beam 0 (+12.75 deg, top ring), column 0 (theta_e = 2 pi), range 10 m, computed in double.
  const double pi = 3.14159265358979323846;
  const double r = 10000.0, n = 15.806;
  const double te = 2 * pi, ta = -2 * pi * info.beam_azimuth_deg[0] / 360, phi = 2 * pi * 12.75 / 360;
  const double x = (r - n) * std::cos(te + ta) * std::cos(phi) + n * std::cos(te);
  const double y = (r - n) * std::sin(te + ta) * std::cos(phi) + n * std::sin(te);
  const double z = (r - n) * std::sin(phi);
  // lidar_to_sensor: x -> -x, y -> -y, z + 36.18 mm.
  const Eigen::Vector3f p = asm_.point_m(0, 0, 10000);
  EXPECT_NEAR(p.x(), -x / 1000, 1e-4);
  EXPECT_NEAR(p.y(), -y / 1000, 1e-4);
  EXPECT_NEAR(p.z(), (z + 36.18) / 1000, 1e-4);
  EXPECT_EQ(asm_.order().ring_of_beam[0], 31U);  // highest beam is the top ring
  EXPECT_EQ(asm_.order().ring_of_beam[31], 0U);
}

TEST(OusterGolden, GivenDuplicateIdPcap_WhenRead_ThenOneDatagramReassembledFromTheFreshFirstFragment) {
  const auto file = load(lidar_data("ouster/duplicate_id.pcap"));
  std::vector<std::vector<std::uint8_t>> got;
  const auto counters = saflip::test::for_each_datagram(file, [&](const saflip::drivers::pcap::Datagram& d) {
    EXPECT_TRUE(d.reassembled);
    EXPECT_EQ(d.dst_port, 34636);
    got.emplace_back(d.payload.begin(), d.payload.end());
  });
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].size(), 8448U);  // UDP length 8456 - 8
  EXPECT_EQ(counters.fragments, 7U);
  EXPECT_EQ(counters.fragment_timeouts, 1U);    // the first copy is 88 s older
  EXPECT_EQ(counters.udp_checksum_errors, 0U);  // the reassembled datagram's checksum verifies
  EXPECT_EQ(counters.reassembled, 1U);
}

namespace {

// The Ouster SDK's digest of a scan: MD5 of the staggered RANGE image (beam-major, uint32 mm) and
// of the column TIMESTAMPs (uint64 ns). Rebuilt here from our decoded scan.
void expect_sdk_digest(const std::string& pcap, const std::string& meta, const std::string& digest) {
  const o::SensorInfo info = metadata(meta);
  o::ScanAssembler asm_;
  const char* what = nullptr;
  ASSERT_TRUE(asm_.init(info, what));
  const auto file = load(lidar_data(pcap));
  bool got = false;
  saflip::test::for_each_datagram(file, [&](const saflip::drivers::pcap::Datagram& d) {
    if (d.dst_port == info.udp_port_lidar && asm_.add(d.payload, d.t_ns)) {
      got = true;
    }
  });
  ASSERT_TRUE(got);
  const auto& s = asm_.completed();
  std::vector<std::uint8_t> range_bytes, ts_bytes;
  for (std::uint32_t b = 0; b < info.pixels_per_column; ++b) {
    for (std::uint32_t c = 0; c < s.columns(); ++c) {
      const auto mm =
          static_cast<std::uint32_t>(std::lround(s.range_m()[s.index(asm_.order().ring_of_beam[b], c)] * 1000.0F));
      for (int k = 0; k < 4; ++k) {
        range_bytes.push_back(static_cast<std::uint8_t>(mm >> (8 * k)));
      }
    }
  }
  for (std::uint32_t c = 0; c < s.columns(); ++c) {
    const auto ts = static_cast<std::uint64_t>(s.meta.sensor_time_ns) + s.t_offset_ns()[s.index(0, c)];
    for (int k = 0; k < 8; ++k) {
      ts_bytes.push_back(static_cast<std::uint8_t>(ts >> (8 * k)));
    }
  }
  const auto dig = load(lidar_data(digest));
  const std::string text(dig.begin(), dig.end());
  auto scan_hash = [&text](const std::string& field) {
    // "scans": [{ ..., "FIELD": "hash", ... }]: the entry after the "scans" key.
    const std::size_t scans = text.find("\"scans\"");
    const std::size_t at = text.find("\"" + field + "\"", scans);
    const std::size_t q = text.find('"', text.find(':', at) + 1);
    return text.substr(q + 1, 32);
  };
  EXPECT_EQ(saflip::test::md5_hex(range_bytes), scan_hash("RANGE"));
  EXPECT_EQ(saflip::test::md5_hex(ts_bytes), scan_hash("TIMESTAMP"));
}

}  // namespace

TEST(OusterGolden, GivenOs1_32Capture_WhenDecoded_ThenRangesAndTimestampsMatchTheSdkDigestBitForBit) {
  expect_sdk_digest("ouster/OS-1-32-G_v2.1.1_1024x10.pcap", "ouster/OS-1-32-G_v2.1.1_1024x10.json",
                    "ouster/OS-1-32-G_v2.1.1_1024x10_digest.json");
}

TEST(OusterGolden, GivenOs2_128Rng19Capture_WhenDecoded_ThenRangesAndTimestampsMatchTheSdkDigestBitForBit) {
  expect_sdk_digest("ouster/OS-2-128-U1_v2.3.0_1024x10.pcap", "ouster/OS-2-128-U1_v2.3.0_1024x10.json",
                    "ouster/OS-2-128-U1_v2.3.0_1024x10_digest.json");
}
