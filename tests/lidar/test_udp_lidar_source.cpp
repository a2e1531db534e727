// The firmware's LiDAR path over real loopback sockets: drivers/lidar_source's Velodyne and Ouster
// sources reading a net::UdpReceiver (as hal::DatagramSource). Encoded packets sent with UdpSender
// come back as the scans the pure assembler makes, with kernel receive times; position and IMU
// packets travel on their own sockets; poll() allocates nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "saflip/lidar_source/packet_lidar_source.hpp"
#include "saflip/net/udp_receiver.hpp"
#include "saflip/ouster/ouster_packet.hpp"
#include "saflip/test/alloc_guard.hpp"
#include "saflip/velodyne/velodyne_encoder.hpp"
#include "saflip/velodyne/velodyne_position.hpp"

namespace v = saflip::drivers::velodyne;
namespace o = saflip::drivers::ouster;
namespace net = saflip::drivers::net;
using saflip::drivers::lidar_source::OusterSource;
using saflip::drivers::lidar_source::VelodyneSource;

namespace {

net::UdpConfig loopback() {
  net::UdpConfig c;
  c.bind_address = "127.0.0.1";
  c.port = 0;
  return c;
}

std::vector<std::array<std::uint8_t, v::kPacketBytes>> vlp16_stream(std::size_t count, std::vector<float>& ranges) {
  const v::EncoderConfig cfg{v::Model::kVlp16, v::ReturnMode::kStrongest, 600.0, 0x22};
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> range(1.0F, 90.0F);
  std::vector<std::array<std::uint8_t, v::kPacketBytes>> out(count);
  std::vector<float> r(24 * v::kLasers);
  std::vector<std::uint8_t> in(24 * v::kLasers, 9);
  for (std::size_t k = 0; k < count; ++k) {
    for (float& x : r) {
      x = range(rng);
    }
    ranges.insert(ranges.end(), r.begin(), r.end());
    v::encode_ranges(cfg,
                     static_cast<std::uint32_t>(std::lround(static_cast<double>(k) * v::packet_period_us(cfg.mode))),
                     35000.0 + static_cast<double>(k) * v::azimuth_step_per_packet_cdeg(cfg), r, in, {}, {}, out[k]);
  }
  return out;
}

}  // namespace

TEST(UdpLidarSource,
     GivenVelodynePacketsOnLoopback_WhenPolled_ThenTheWrappedScansArriveWithTheSentRangesAndPositionsOnTheirSocket) {
  net::UdpReceiver data_rx, pos_rx;
  std::string err;
  ASSERT_TRUE(data_rx.open(loopback(), err)) << err;
  ASSERT_TRUE(pos_rx.open(loopback(), err)) << err;
  VelodyneSource src;
  ASSERT_TRUE(src.init({v::Model::kVlp16}, data_rx));
  saflip::hal::LidarScan scan;
  ASSERT_TRUE(scan.init(src.rings(), src.max_columns()));
  net::UdpSender tx, tx_pos;
  ASSERT_TRUE(tx.open("127.0.0.1", data_rx.local_port(), err)) << err;
  ASSERT_TRUE(tx_pos.open("127.0.0.1", pos_rx.local_port(), err)) << err;
  std::vector<float> ranges;
  const auto packets = vlp16_stream(100, ranges);  // wrap after ~2.1 packets: scan 0 partial, then a full turn
  std::vector<saflip::hal::LidarScan> got;
  for (std::size_t k = 0; k < packets.size(); ++k) {
    ASSERT_TRUE(tx.send(packets[k]));
    if (src.poll(scan) == saflip::hal::LidarPoll::kScan) {
      got.push_back(scan);
    }
  }
  v::PositionPacket p;
  p.timestamp_us = 777;
  p.pps = v::PpsStatus::kLocked;
  std::array<std::uint8_t, v::kPositionPacketBytes> pb{};
  v::encode_position_packet(p, pb);
  ASSERT_TRUE(tx_pos.send(pb));
  ASSERT_TRUE(tx.send(std::vector<std::uint8_t>(1212, 0)));  // not a VLP-16 packet
  for (int polls = 0; polls < 100 && src.counters().dropped(saflip::hal::LidarDrop::kWrongSize) == 0; ++polls) {
    src.poll(scan);
  }
  std::vector<v::PositionPacket> positions;
  for (int polls = 0; polls < 100 && positions.empty(); ++polls) {
    const int n = pos_rx.receive();
    for (int i = 0; i < n; ++i) {
      v::PositionPacket got_pos;
      saflip::hal::LidarDrop why{};
      ASSERT_TRUE(v::decode_position_packet(pos_rx.datagram(static_cast<std::size_t>(i)).payload, got_pos, why));
      positions.push_back(got_pos);
    }
  }
  ASSERT_EQ(got.size(), 2U);  // wraps after packets 2.1 and 77.4: the partial head, one full turn
  EXPECT_FALSE(got[0].meta.complete);
  EXPECT_TRUE(got[1].meta.complete);
  EXPECT_GT(got[1].meta.t_ns, got[0].meta.t_ns);
  EXPECT_GT(got[0].meta.t_ns, 0);  // kernel receive time
  ASSERT_EQ(positions.size(), 1U);
  EXPECT_EQ(positions[0].timestamp_us, 777U);
  EXPECT_EQ(positions[0].pps, v::PpsStatus::kLocked);
  EXPECT_EQ(src.counters().dropped(saflip::hal::LidarDrop::kWrongSize), 1U);
  // The head scan's columns are the first sent columns, ranges to the format's 2 mm.
  for (std::uint32_t c = 0; c < got[0].columns(); ++c) {
    for (std::uint32_t r = 0; r < 16; ++r) {
      EXPECT_NEAR(got[0].range_m()[got[0].index(r, c)], ranges[c * 16 + r], 0.0011F);
    }
  }
}

TEST(UdpLidarSource, GivenAWarmVelodyneSource_WhenPollingACompleteTurn_ThenNothingIsAllocated) {
  net::UdpReceiver rx;
  std::string err;
  ASSERT_TRUE(rx.open(loopback(), err)) << err;
  VelodyneSource src;
  ASSERT_TRUE(src.init({v::Model::kVlp16}, rx));
  saflip::hal::LidarScan scan;
  ASSERT_TRUE(scan.init(src.rings(), src.max_columns()));
  net::UdpSender tx;
  ASSERT_TRUE(tx.open("127.0.0.1", rx.local_port(), err));
  std::vector<float> ranges;
  const auto packets = vlp16_stream(240, ranges);
  int scans = 0;
  for (std::size_t k = 0; k < 120; ++k) {  // warm-up: both assembler buffers and the batch slots
    tx.send(packets[k]);
    scans += src.poll(scan) == saflip::hal::LidarPoll::kScan ? 1 : 0;
  }
  saflip::test::AllocGuard guard;
  for (std::size_t k = 120; k < packets.size(); ++k) {
    tx.send(packets[k]);
    scans += src.poll(scan) == saflip::hal::LidarPoll::kScan ? 1 : 0;
  }
  EXPECT_TRUE(saflip::test::no_alloc(guard.stop()));
  EXPECT_EQ(scans, 4);  // wraps after packets 2.1, 77.4, 152.8 and 228.1
  EXPECT_TRUE(scan.meta.complete);
  EXPECT_NEAR(scan.columns(), 1808.4, 2.0);
}

TEST(UdpLidarSource, GivenAnOusterFrameAndImuOnLoopback_WhenPolled_ThenOneCompleteScanAndTheImuSample) {
  o::SensorInfo info;
  info.pixels_per_column = 16;
  info.columns_per_frame = 512;
  info.column_window_last = 511;
  info.lidar_origin_to_beam_origin_mm = 15.806;
  for (int b = 0; b < 16; ++b) {
    info.beam_altitude_deg.push_back(15.0 - 2.0 * b);
    info.beam_azimuth_deg.push_back(0.0);
  }
  net::UdpReceiver lidar_rx, imu_rx;
  std::string err;
  ASSERT_TRUE(lidar_rx.open(loopback(), err)) << err;
  ASSERT_TRUE(imu_rx.open(loopback(), err)) << err;
  OusterSource src;
  const char* what = nullptr;
  ASSERT_TRUE(src.init(info, lidar_rx, what)) << what;
  saflip::hal::LidarScan scan;
  ASSERT_TRUE(scan.init(src.rings(), src.max_columns()));
  net::UdpSender tx;
  ASSERT_TRUE(tx.open("127.0.0.1", lidar_rx.local_port(), err));
  const o::BeamOrder order = o::beam_order(info);
  std::vector<float> r(std::size_t{16} * 16, 12.345F);
  std::vector<std::uint8_t> refl(std::size_t{16} * 16, 1);
  std::vector<o::ColumnInput> cols(16);
  std::vector<std::uint8_t> pkt(o::packet_format(info.profile, 16).packet_bytes);
  int scans = 0;
  for (std::uint32_t first = 0; first < 512; first += 16) {
    for (std::uint32_t c = 0; c < 16; ++c) {
      cols[c] = {1000 + first + c, static_cast<std::uint16_t>(first + c), true};
    }
    ASSERT_TRUE(o::encode_packet(info, order, 3, cols, r, refl, pkt));
    ASSERT_TRUE(tx.send(pkt));
    scans += src.poll(scan) == saflip::hal::LidarPoll::kScan ? 1 : 0;
  }
  net::UdpSender tx_imu;
  ASSERT_TRUE(tx_imu.open("127.0.0.1", imu_rx.local_port(), err));
  std::array<std::uint8_t, o::kImuPacketBytes> ib{};
  o::encode_imu_packet({11, 12, 13, {0.0F, 0.0F, 1.0F}, {0.5F, 0.0F, 0.0F}}, ib);
  ASSERT_TRUE(tx_imu.send(ib));
  std::vector<o::ImuPacket> imus;
  for (int polls = 0; polls < 100 && imus.empty(); ++polls) {
    const int n = imu_rx.receive();
    for (int i = 0; i < n; ++i) {
      o::ImuPacket imu;
      saflip::hal::LidarDrop why{};
      ASSERT_TRUE(o::decode_imu_packet(imu_rx.datagram(static_cast<std::size_t>(i)).payload, imu, why));
      imus.push_back(imu);
    }
  }
  ASSERT_EQ(imus.size(), 1U);
  EXPECT_EQ(imus[0].gyro_ns, 13U);
  EXPECT_EQ(imus[0].accel_g[2], 1.0F);
  ASSERT_EQ(scans, 1);
  EXPECT_TRUE(scan.meta.complete);
  EXPECT_EQ(scan.meta.frame_id, 3U);
  EXPECT_EQ(scan.valid_count(), 16U * 512U);
  EXPECT_NEAR(scan.range_m()[scan.index(7, 300)], 12.345F, 1e-3F);
}
