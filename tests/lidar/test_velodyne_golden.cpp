// Golden tests on real Velodyne captures (../shared/data/lidar/velodyne, SOURCES.md): the facts
// stated there, counts read from the files, and plausible geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "capture.hpp"
#include "saflip/velodyne/velodyne_packet.hpp"
#include "saflip/velodyne/velodyne_position.hpp"
#include "saflip/velodyne/velodyne_scan.hpp"

namespace v = saflip::drivers::velodyne;
using saflip::hal::LidarDrop;
using saflip::test::lidar_data;
using saflip::test::load;

namespace {

struct ScanSummary {
  bool complete;
  std::uint32_t columns;
  std::size_t valid;
  float min_range_m, max_range_m;
  std::uint32_t max_t_offset_ns;
};

ScanSummary summarise(const saflip::hal::LidarScan& s) {
  ScanSummary out{s.meta.complete, s.columns(), s.valid_count(), 1e9F, 0.0F, 0};
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.valid()[i] != 0) {
      out.min_range_m = std::min(out.min_range_m, s.range_m()[i]);
      out.max_range_m = std::max(out.max_range_m, s.range_m()[i]);
      // The point lies at its range from the origin: xyz and range agree.
      EXPECT_NEAR(s.xyz_m()[i].norm(), s.range_m()[i], 1e-3F);
    } else {
      EXPECT_TRUE(std::isnan(s.xyz_m()[i].x()));
    }
    out.max_t_offset_ns = std::max(out.max_t_offset_ns, s.t_offset_ns()[i]);
  }
  return out;
}

struct CaptureRun {
  std::vector<ScanSummary> scans;
  std::uint32_t position_packets = 0;
  std::vector<v::PositionPacket> positions;
  std::vector<std::uint32_t> data_timestamps_us;
  saflip::hal::LidarCounters counters;
  double mean_rpm = 0;
};

CaptureRun run_payloads(const std::vector<std::span<const std::uint8_t>>& payloads, v::Model model) {
  CaptureRun run;
  v::ScanAssembler asm_;
  EXPECT_TRUE(asm_.init(v::ScanConfig{model}));
  v::Packet pkt;
  double rpm_sum = 0;
  std::uint32_t n = 0;
  for (const auto& p : payloads) {
    LidarDrop why{};
    if (!v::decode_packet(p, model, pkt, why)) {
      asm_.counters().count(why);
      continue;
    }
    run.data_timestamps_us.push_back(pkt.timestamp_us);
    if (asm_.add(pkt, 0)) {
      run.scans.push_back(summarise(asm_.completed()));
    }
    rpm_sum += asm_.rpm();
    ++n;
  }
  if (asm_.flush()) {
    run.scans.push_back(summarise(asm_.completed()));
  }
  run.counters = asm_.counters();
  run.mean_rpm = n > 0 ? rpm_sum / n : 0;
  return run;
}

CaptureRun run_pcap(const std::string& rel, v::Model model) {
  const auto file = load(lidar_data(rel));
  std::vector<std::vector<std::uint8_t>> data;
  CaptureRun run;
  saflip::test::for_each_datagram(file, [&](const saflip::drivers::pcap::Datagram& d) {
    if (d.dst_port == v::kDataPort) {
      data.emplace_back(d.payload.begin(), d.payload.end());
    } else if (d.dst_port == v::kPositionPort) {
      v::PositionPacket pos;
      LidarDrop why{};
      EXPECT_TRUE(v::decode_position_packet(d.payload, pos, why));
      run.positions.push_back(pos);
    }
  });
  std::vector<std::span<const std::uint8_t>> spans(data.begin(), data.end());
  CaptureRun r = run_payloads(spans, model);
  r.positions = run.positions;
  return r;
}

std::size_t count_complete(const CaptureRun& r) {
  std::size_t n = 0;
  for (const auto& s : r.scans) {
    n += s.complete ? 1 : 0;
  }
  return n;
}

}  // namespace

TEST(VelodyneGolden, GivenEinridePacket_WhenDecoded_ThenAzimuthTimestampAndModesMatchSources) {
  const auto file = load(lidar_data("velodyne/einride-vlp16-packet.bin"));
  ASSERT_EQ(file.size(), 1206U);
  v::Packet pkt;
  LidarDrop why{};
  ASSERT_TRUE(v::decode_packet(file, v::Model::kVlp16, pkt, why));
  EXPECT_EQ(pkt.blocks[0].azimuth_cdeg, 0x2866);  // 103.42 deg
  EXPECT_EQ(pkt.timestamp_us, 0x9EEA6B9BU);
  EXPECT_EQ(pkt.mode, v::ReturnMode::kStrongest);
  EXPECT_EQ(pkt.product_id, 0x22);
  // Azimuth advances about 40 units per block at 600 rpm.
  for (std::size_t b = 1; b < v::kBlocks; ++b) {
    const int d = (pkt.blocks[b].azimuth_cdeg - pkt.blocks[b - 1].azimuth_cdeg + 36000) % 36000;
    EXPECT_GE(d, 38);
    EXPECT_LE(d, 42);
  }
}

TEST(VelodyneGolden, GivenEinridePacket_WhenAssembled_ThenFirstFiringLiesAtTheBlockAzimuth) {
  const auto file = load(lidar_data("velodyne/einride-vlp16-packet.bin"));
  v::Packet pkt;
  LidarDrop why{};
  ASSERT_TRUE(v::decode_packet(file, v::Model::kVlp16, pkt, why));
  v::ScanAssembler a;
  ASSERT_TRUE(a.init({v::Model::kVlp16}));
  a.add(pkt, 0);
  ASSERT_TRUE(a.flush());
  const auto& s = a.completed();
  EXPECT_EQ(s.columns(), 24U);
  EXPECT_EQ(s.meta.sensor_time_ns, 0x9EEA6B9BLL * 1000);
  std::size_t checked = 0;
  for (std::uint32_t ring = 0; ring < 16; ++ring) {
    const std::size_t i = s.index(ring, 0);
    if (s.valid()[i] == 0) {
      continue;
    }
    const Eigen::Vector3f p = s.xyz_m()[i];
    double az_deg = static_cast<double>(std::atan2(-p.y(), p.x())) * 180.0 / 3.14159265358979323846;
    az_deg += az_deg < 0 ? 360.0 : 0.0;
    // 103.42 deg plus at most 15 lasers x 2.304 us of rotation (0.2 deg at 600 rpm).
    EXPECT_GE(az_deg, 103.42 - 0.006);
    EXPECT_LE(az_deg, 103.42 + 0.22);
    ++checked;
  }
  EXPECT_GT(checked, 0U);
}

TEST(VelodyneGolden, GivenEinridePacket_WhenReencoded_ThenBytesAreIdentical) {
  const auto file = load(lidar_data("velodyne/einride-vlp16-packet.bin"));
  v::Packet pkt;
  LidarDrop why{};
  ASSERT_TRUE(v::decode_packet(file, v::Model::kVlp16, pkt, why));
  std::array<std::uint8_t, v::kPacketBytes> out{};
  v::encode_packet(pkt, out);
  EXPECT_TRUE(std::equal(out.begin(), out.end(), file.begin()));
}

TEST(VelodyneGolden, GivenEinrideRecording_WhenAssembled_ThenTwelveCompleteScansAt600Rpm) {
  const auto file = load(lidar_data("velodyne/einride-vlp16-recording.bin"));
  saflip::drivers::pcap::RawReader raw;
  raw.open(file, v::kPacketBytes);
  std::vector<std::span<const std::uint8_t>> payloads;
  std::span<const std::uint8_t> p;
  while (raw.next(p) == saflip::drivers::pcap::ReadResult::kDatagram) {
    payloads.push_back(p);
  }
  ASSERT_EQ(payloads.size(), 1000U);
  const CaptureRun run = run_payloads(payloads, v::Model::kVlp16);
  EXPECT_EQ(run.counters.packets_decoded, 1000U);
  EXPECT_EQ(run.counters.lost_packets, 0U);
  for (std::size_t i = 1; i < run.data_timestamps_us.size(); ++i) {
    const auto dt = run.data_timestamps_us[i] - run.data_timestamps_us[i - 1];
    EXPECT_TRUE(dt == 1327 || dt == 1328) << "packet " << i << " dt " << dt;
  }
  EXPECT_NEAR(run.mean_rpm, 600.0, 2.0);
  // 13 azimuth wraps in 1000 packets: partial head, 12 complete revolutions, partial tail.
  ASSERT_EQ(run.scans.size(), 14U);
  EXPECT_FALSE(run.scans.front().complete);
  EXPECT_FALSE(run.scans.back().complete);
  EXPECT_EQ(count_complete(run), 12U);
  for (std::size_t i = 1; i + 1 < run.scans.size(); ++i) {
    const ScanSummary& s = run.scans[i];
    // 18,084 firing columns per second / 10 rev/s.
    EXPECT_GE(s.columns, 1800U);
    EXPECT_LE(s.columns, 1818U);
    EXPECT_GT(s.valid, 10000U);
    EXPECT_GT(s.min_range_m, 0.0F);
    EXPECT_LE(s.max_range_m, 131.07F);
    // One revolution lasts 100 ms.
    EXPECT_NEAR(static_cast<double>(s.max_t_offset_ns), 100e6, 1e6);
  }
}

TEST(VelodyneGolden, GivenRustPcapWithOldFirmware_WhenDecodedAsVlp16_ThenProduct0x21AcceptedAndPositionsRead) {
  const CaptureRun run = run_pcap("velodyne/rust-lidar-utils-velodyne_vlp16.pcap", v::Model::kVlp16);
  EXPECT_EQ(run.counters.packets_decoded, 84U);
  EXPECT_EQ(run.counters.lost_packets, 0U);
  EXPECT_EQ(run.counters.dropped(LidarDrop::kWrongModel), 0U);
  ASSERT_EQ(run.positions.size(), 16U);
  EXPECT_EQ(run.positions[0].timestamp_us, 332921185U);
  for (const auto& pos : run.positions) {
    EXPECT_EQ(pos.pps, v::PpsStatus::kAbsent);
    EXPECT_EQ(pos.nmea_length, 0U);
    // Position and data packets share the sensor clock: within a second of the data.
    EXPECT_LT(std::abs(static_cast<double>(pos.timestamp_us) - run.data_timestamps_us.front()), 1e6);
  }
  EXPECT_NEAR(run.mean_rpm, 600.0, 3.0);
  EXPECT_EQ(run.scans.size(), 2U);  // one wrap: two partial scans
  EXPECT_EQ(count_complete(run), 0U);
}

TEST(VelodyneGolden, GivenVeloviewPcap_WhenAssembled_ThenFiftyCompleteScansAt1200Rpm) {
  const CaptureRun run = run_pcap("velodyne/veloview-vlp-16-test-90deg-1-50-frames.pcap", v::Model::kVlp16);
  EXPECT_EQ(run.counters.packets_decoded, 1902U);
  EXPECT_EQ(run.counters.lost_packets, 0U);  // every timestamp step is 1327 or 1328 us
  EXPECT_EQ(run.positions.size(), 367U);
  EXPECT_NEAR(run.mean_rpm, 1200.0, 6.0);
  EXPECT_EQ(count_complete(run), 50U);
  EXPECT_EQ(run.scans.size(), 52U);
  for (std::size_t i = 1; i + 1 < run.scans.size(); ++i) {
    EXPECT_GE(run.scans[i].columns, 895U);
    EXPECT_LE(run.scans[i].columns, 912U);
    EXPECT_LE(run.scans[i].max_range_m, 131.07F);
  }
}

TEST(VelodyneGolden, GivenVeloviewPcap_WhenConfiguredAsHiRes_ThenEveryPacketIsCountedAsWrongModel) {
  const CaptureRun run = run_pcap("velodyne/veloview-vlp-16-test-90deg-1-50-frames.pcap", v::Model::kVlp16HiRes);
  EXPECT_EQ(run.counters.packets_decoded, 0U);
  EXPECT_EQ(run.counters.dropped(LidarDrop::kWrongModel), 1902U);
}

TEST(VelodyneGolden, GivenVli16Clone_WhenDecodedAsVlp16_ThenRejectedAsWrongSize) {
  const auto file = load(lidar_data("ouster/VLI-16-one-packet.pcap"));
  std::vector<std::vector<std::uint8_t>> data;
  saflip::test::for_each_datagram(file, [&](const saflip::drivers::pcap::Datagram& d) {
    EXPECT_EQ(d.dst_port, v::kDataPort);
    data.emplace_back(d.payload.begin(), d.payload.end());
  });
  ASSERT_EQ(data.size(), 1U);
  EXPECT_EQ(data[0].size(), 1212U);
  std::vector<std::span<const std::uint8_t>> spans(data.begin(), data.end());
  const CaptureRun run = run_payloads(spans, v::Model::kVlp16);
  EXPECT_EQ(run.counters.packets_decoded, 0U);
  EXPECT_EQ(run.counters.dropped(LidarDrop::kWrongSize), 1U);
  EXPECT_TRUE(run.scans.empty());
}

TEST(VelodyneGolden, GivenVeloviewCalibration_WhenCompared_ThenOurVlp16TableAndDistanceUnitMatchIt) {
  const auto bytes = load(lidar_data("velodyne/veloview-VLP-16.xml"));
  const std::string xml(bytes.begin(), bytes.end());
  // Values of <tag>...</tag> in file order (the file lists 64 slots; the VLP-16 uses the first 16).
  auto values = [&xml](const std::string& tag) {
    std::vector<double> out;
    const std::string open = "<" + tag + ">";
    for (std::size_t at = xml.find(open); at != std::string::npos; at = xml.find(open, at + 1)) {
      out.push_back(std::stod(xml.substr(at + open.size(), 32)));
    }
    return out;
  };
  const auto vert = values("vertCorrection_");
  ASSERT_GE(vert.size(), 16U);
  const auto& info = v::model_info(v::Model::kVlp16);
  for (std::size_t l = 0; l < 16; ++l) {
    EXPECT_DOUBLE_EQ(vert[l], static_cast<double>(info.vertical_deg[l])) << "laser " << l;
  }
  for (const char* tag : {"rotCorrection_", "distCorrection_", "vertOffsetCorrection_", "horizOffsetCorrection_"}) {
    const auto c = values(tag);
    ASSERT_GE(c.size(), 16U) << tag;
    for (std::size_t l = 0; l < 16; ++l) {
      EXPECT_EQ(c[l], 0.0) << tag << " laser " << l;  // the decoder applies no per-laser offsets
    }
  }
  const auto lsb = values("distLSB_");
  ASSERT_EQ(lsb.size(), 1U);
  EXPECT_NEAR(lsb[0] / 100.0, static_cast<double>(v::kDistanceUnitM), 1e-9);  // 0.2 cm = 2 mm
}
