// Ouster codec and scan assembly on synthetic packets made by the encoder: round trips for every
// channel count in LEGACY and for RNG19, lost and late packets, invalid columns, foreign sensors,
// IMU packets, metadata errors, and no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "saflip/ouster/ouster_metadata.hpp"
#include "saflip/ouster/ouster_scan.hpp"
#include "saflip/test/alloc_guard.hpp"

namespace o = saflip::drivers::ouster;
using saflip::hal::LidarDrop;

namespace {

o::SensorInfo make_info(o::Profile profile, std::uint32_t n, std::uint32_t w = 1024) {
  o::SensorInfo info;
  info.profile = profile;
  info.pixels_per_column = n;
  info.columns_per_frame = w;
  info.column_window_last = w - 1;
  info.lidar_origin_to_beam_origin_mm = 15.806;
  for (std::uint32_t b = 0; b < n; ++b) {
    // Descending like real metadata, with a staggered azimuth pattern.
    info.beam_altitude_deg.push_back(22.5 - 45.0 * b / (n - 1));
    info.beam_azimuth_deg.push_back(b % 4 == 0 ? 3.0 : (b % 4 == 1 ? 1.0 : (b % 4 == 2 ? -1.0 : -3.0)));
  }
  return info;
}

struct Frame {
  std::vector<std::vector<std::uint8_t>> packets;
  std::vector<float> ranges_m;  // W x N, column-major ring order
};

Frame make_frame(const o::SensorInfo& info, std::uint16_t frame_id, std::uint32_t seed = 3,
                 const std::vector<std::uint32_t>& invalid_columns = {}) {
  const o::BeamOrder order = o::beam_order(info);
  const std::uint32_t n = info.pixels_per_column;
  const std::size_t bytes = o::packet_format(info.profile, n).packet_bytes;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> range(0.3F, 200.0F);
  Frame f;
  f.ranges_m.resize(static_cast<std::size_t>(info.columns_per_frame) * n);
  for (float& r : f.ranges_m) {
    r = rng() % 8 == 0 ? 0.0F : std::round(range(rng) * 1000.0F) / 1000.0F;
  }
  std::vector<std::uint8_t> refl(std::size_t{16} * n, 77);
  for (std::uint32_t first = 0; first < info.columns_per_frame; first += 16) {
    std::vector<o::ColumnInput> cols(16);
    for (std::uint32_t c = 0; c < 16; ++c) {
      cols[c].measurement_id = static_cast<std::uint16_t>(first + c);
      cols[c].timestamp_ns = 5'000'000'000ULL + frame_id * 100'000'000ULL + (first + c) * 97'656ULL;
      cols[c].valid = std::find(invalid_columns.begin(), invalid_columns.end(), first + c) == invalid_columns.end();
    }
    std::vector<std::uint8_t> pkt(bytes);
    EXPECT_TRUE(o::encode_packet(
        info, order, frame_id, cols,
        std::span<const float>(f.ranges_m).subspan(static_cast<std::size_t>(first) * n, std::size_t{16} * n), refl,
        pkt));
    f.packets.push_back(std::move(pkt));
  }
  return f;
}

void expect_frame(const saflip::hal::LidarScan& s, const Frame& f, std::uint32_t n, std::uint32_t w) {
  ASSERT_EQ(s.rings(), n);
  ASSERT_EQ(s.columns(), w);
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (f.ranges_m[i] == 0.0F) {
      EXPECT_EQ(s.valid()[i], 0);
      EXPECT_TRUE(std::isnan(s.xyz_m()[i].x()));
    } else {
      ASSERT_EQ(s.valid()[i], 1) << i;
      EXPECT_NEAR(s.range_m()[i], f.ranges_m[i], 5e-4F);  // 1 mm resolution
      EXPECT_EQ(s.intensity()[i], 77);
    }
  }
}

}  // namespace

class OusterRoundTrip : public ::testing::TestWithParam<std::tuple<o::Profile, std::uint32_t>> {};

TEST_P(OusterRoundTrip, GivenAFrame_WhenEncodedAndAssembled_ThenOneCompleteScanWithTheSameRanges) {
  const auto [profile, n] = GetParam();
  const o::SensorInfo info = make_info(profile, n);
  const Frame f = make_frame(info, 42);
  EXPECT_EQ(f.packets[0].size(),
            profile == o::Profile::kLegacy ? 16U * (16U + 12U * n + 4U) : 64U + 16U * (12U + 12U * n));
  o::ScanAssembler a;
  const char* what = nullptr;
  ASSERT_TRUE(a.init(info, what)) << what;
  int finished = 0;
  for (const auto& p : f.packets) {
    finished += a.add(p, 1) ? 1 : 0;
  }
  ASSERT_EQ(finished, 1);  // the window's last column ends the scan without waiting
  const auto& s = a.completed();
  EXPECT_TRUE(s.meta.complete);
  EXPECT_EQ(s.meta.frame_id, 42U);
  EXPECT_EQ(s.meta.packets_used, 64U);
  EXPECT_EQ(s.meta.sensor_time_ns, 5'000'000'000LL + 42 * 100'000'000LL);
  EXPECT_EQ(s.t_offset_ns()[s.index(0, 1023)], 1023U * 97'656U);
  expect_frame(s, f, n, 1024);
  // Ring 0 is the lowest beam: its points point down.
  for (std::uint32_t c = 0; c < 1024; ++c) {
    const std::size_t i = s.index(0, c);
    if (s.valid()[i] != 0 && s.range_m()[i] > 1.0F) {
      EXPECT_LT(s.xyz_m()[i].z(), 0.0F);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Profiles, OusterRoundTrip,
                         ::testing::Values(std::make_tuple(o::Profile::kLegacy, 16U),
                                           std::make_tuple(o::Profile::kLegacy, 32U),
                                           std::make_tuple(o::Profile::kLegacy, 64U),
                                           std::make_tuple(o::Profile::kLegacy, 128U),
                                           std::make_tuple(o::Profile::kRng19Rfl8Sig16Nir16, 64U),
                                           std::make_tuple(o::Profile::kRng19Rfl8Sig16Nir16, 128U)));

TEST(OusterCodec, GivenAPoint_WhenConverted_ThenItLiesAtTheRangeAlongTheBeamFromTheBeamOrigin) {
  o::SensorInfo info = make_info(o::Profile::kLegacy, 32);
  info.lidar_to_sensor_transform = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  o::ScanAssembler a;
  const char* what = nullptr;
  ASSERT_TRUE(a.init(info, what));
  // Column 256 of 1024: theta_e = 2 pi (1 - 1/4) -> beam origin at n along -y.
  const Eigen::Vector3f p = a.point_m(5, 256, 20000);
  const Eigen::Vector3f origin(0.0F, -0.015806F, 0.0F);
  EXPECT_NEAR((p - origin).norm(), 20.0F - 0.015806F, 1e-4F);
  EXPECT_NEAR(std::asin((p - origin).z() / (p - origin).norm()) * 180.0F / 3.14159265F,
              static_cast<float>(info.beam_altitude_deg[5]), 1e-3F);
}

TEST(OusterCodec, GivenLostPackets_WhenTheNextFrameStarts_ThenThePartialScanCountsItsLostColumns) {
  const o::SensorInfo info = make_info(o::Profile::kLegacy, 16);
  const Frame f1 = make_frame(info, 7);
  const Frame f2 = make_frame(info, 8);
  o::ScanAssembler a;
  const char* what = nullptr;
  ASSERT_TRUE(a.init(info, what));
  for (std::size_t k = 0; k < f1.packets.size(); ++k) {
    if (k == 10 || k == 11 || k == 63) {
      continue;
    }
    EXPECT_FALSE(a.add(f1.packets[k], 0));
  }
  ASSERT_TRUE(a.add(f2.packets[0], 0));  // frame id change ends frame 7
  const auto& s = a.completed();
  EXPECT_FALSE(s.meta.complete);
  EXPECT_EQ(s.meta.frame_id, 7U);
  EXPECT_EQ(s.meta.lost_columns, 48U);
  EXPECT_EQ(s.meta.lost_packets, 3U);
  EXPECT_EQ(a.counters().lost_columns, 48U);
  for (std::uint32_t c = 160; c < 192; ++c) {
    EXPECT_EQ(s.valid()[s.index(3, c)], 0);
    EXPECT_TRUE(std::isnan(s.xyz_m()[s.index(3, c)].x()));
  }
  EXPECT_EQ(a.counters().scans_partial, 1U);
  // A late packet of frame 7 does not reopen it.
  EXPECT_FALSE(a.add(f1.packets[63], 0));
  EXPECT_EQ(a.counters().dropped(LidarDrop::kOutOfOrder), 1U);
}

TEST(OusterCodec, GivenColumnsMarkedInvalid_WhenAssembled_ThenTheyAreNaNAndCountedButTheScanIsComplete) {
  const o::SensorInfo info = make_info(o::Profile::kRng19Rfl8Sig16Nir16, 32);
  const Frame f = make_frame(info, 1, 3, {0, 1, 500});
  o::ScanAssembler a;
  const char* what = nullptr;
  ASSERT_TRUE(a.init(info, what));
  for (const auto& p : f.packets) {
    a.add(p, 0);
  }
  const auto& s = a.completed();
  EXPECT_TRUE(s.meta.complete);
  EXPECT_EQ(a.counters().dropped(LidarDrop::kInvalidColumn), 3U);
  for (std::uint32_t r = 0; r < 32; ++r) {
    EXPECT_EQ(s.valid()[s.index(r, 500)], 0);
  }
}

TEST(OusterCodec, GivenMalformedPackets_WhenAdded_ThenEachIsCountedByItsReason) {
  o::SensorInfo info = make_info(o::Profile::kRng19Rfl8Sig16Nir16, 16);
  info.serial = 1234;
  const Frame f = make_frame(info, 1);
  o::ScanAssembler a;
  const char* what = nullptr;
  ASSERT_TRUE(a.init(info, what));
  std::vector<std::uint8_t> p = f.packets[0];
  p.pop_back();
  a.add(p, 0);
  EXPECT_EQ(a.counters().dropped(LidarDrop::kWrongSize), 1U);
  p = f.packets[0];
  p[0] = 2;  // packet type
  a.add(p, 0);
  EXPECT_EQ(a.counters().dropped(LidarDrop::kBadMarker), 1U);
  p = f.packets[0];
  p[7] = 0x99;  // serial
  a.add(p, 0);
  EXPECT_EQ(a.counters().dropped(LidarDrop::kWrongModel), 1U);
  p = f.packets[0];
  p[32 + 8] = 0xFF;
  p[32 + 9] = 0xFF;  // measurement id 65535
  a.add(p, 0);
  EXPECT_EQ(a.counters().dropped(LidarDrop::kBadField), 1U);
  EXPECT_EQ(a.counters().packets_decoded, 0U);
}

TEST(OusterCodec, GivenImuPacket_WhenRoundTripped_ThenFieldsSurviveAndNaNIsRejected) {
  o::ImuPacket in{1, 2, 3, {0.1F, -0.2F, 0.98F}, {1.5F, -2.5F, 3.5F}};
  std::array<std::uint8_t, o::kImuPacketBytes> bytes{};
  o::encode_imu_packet(in, bytes);
  o::ImuPacket out;
  LidarDrop why{};
  ASSERT_TRUE(o::decode_imu_packet(bytes, out, why));
  EXPECT_EQ(out.gyro_ns, 3U);
  EXPECT_EQ(out.accel_g[2], 0.98F);
  EXPECT_EQ(out.gyro_dps[1], -2.5F);
  in.accel_g[1] = std::numeric_limits<float>::quiet_NaN();
  o::encode_imu_packet(in, bytes);
  EXPECT_FALSE(o::decode_imu_packet(bytes, out, why));
  EXPECT_EQ(why, LidarDrop::kBadField);
  EXPECT_FALSE(o::decode_imu_packet(std::span<const std::uint8_t>(bytes.data(), 47), out, why));
  EXPECT_EQ(why, LidarDrop::kWrongSize);
}

TEST(OusterCodec, GivenBadMetadata_WhenParsed_ThenTheErrorNamesTheKey) {
  o::SensorInfo info;
  std::string err;
  EXPECT_FALSE(o::parse_sensor_info("{", "m.json", info, err));
  EXPECT_NE(err.find("m.json"), std::string::npos);
  EXPECT_FALSE(o::parse_sensor_info(R"({"beam_azimuth_angles": [0], "lidar_mode": "1024x10"})", "m.json", info, err));
  EXPECT_NE(err.find("beam_altitude_angles"), std::string::npos) << err;
  EXPECT_FALSE(
      o::parse_sensor_info(R"({"beam_altitude_angles": [1,2], "beam_azimuth_angles": [0,0], "lidar_mode": "1024x10"})",
                           "m.json", info, err));
  EXPECT_NE(err.find("pixels_per_column"), std::string::npos) << err;
  std::string ok16 = R"({"beam_altitude_angles": [)";
  for (int i = 0; i < 16; ++i) {
    ok16 += std::to_string(15 - 2 * i) + (i < 15 ? "," : "");
  }
  ok16 += R"(], "beam_azimuth_angles": [0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0], )";
  EXPECT_FALSE(o::parse_sensor_info(ok16 + R"("lidar_mode": "fast"})", "m.json", info, err));
  EXPECT_NE(err.find("lidar_mode"), std::string::npos) << err;
  EXPECT_FALSE(o::parse_sensor_info(ok16 + R"("lidar_mode": "1024x10", "data_format": {"udp_profile_lidar": "X"}})",
                                    "m.json", info, err));
  EXPECT_NE(err.find("udp_profile_lidar"), std::string::npos) << err;
  for (const char* sn : {"12ab", "x", "99999999999999999999999"}) {  // junk, over 64 bits
    EXPECT_FALSE(
        o::parse_sensor_info(ok16 + R"("lidar_mode": "1024x10", "prod_sn": ")" + sn + "\"}", "m.json", info, err));
    EXPECT_NE(err.find("prod_sn"), std::string::npos) << err;
  }
  ASSERT_TRUE(
      o::parse_sensor_info(ok16 + R"("lidar_mode": "1024x10", "prod_sn": "992029000352"})", "m.json", info, err))
      << err;
  EXPECT_EQ(info.serial, 992029000352U);
  ASSERT_TRUE(o::parse_sensor_info(ok16 + R"("lidar_mode": "2048x10", "prod_line": "OS-0-16"})", "m.json", info, err))
      << err;
  EXPECT_EQ(info.columns_per_frame, 2048U);
  EXPECT_DOUBLE_EQ(info.lidar_origin_to_beam_origin_mm, 27.67);  // the SDK's OS-0 default
}

TEST(OusterCodec, GivenWarmAssembler_WhenAssemblingTwoFrames_ThenNothingIsAllocated) {
  const o::SensorInfo info = make_info(o::Profile::kLegacy, 64);
  const Frame f1 = make_frame(info, 1);
  const Frame f2 = make_frame(info, 2);
  const Frame f3 = make_frame(info, 3);
  o::ScanAssembler a;
  const char* what = nullptr;
  ASSERT_TRUE(a.init(info, what));
  for (const auto& p : f1.packets) {
    a.add(p, 0);
  }
  int finished = 0;
  saflip::test::AllocGuard guard;
  for (const auto& p : f2.packets) {
    finished += a.add(p, 0) ? 1 : 0;
  }
  for (const auto& p : f3.packets) {
    finished += a.add(p, 0) ? 1 : 0;
  }
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(guard.stop()));
  EXPECT_EQ(finished, 2);
}
