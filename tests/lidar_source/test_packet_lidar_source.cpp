// The LiDAR sources turn datagrams into scans through the real codecs: byte-exact packets from the
// encoders in, organised scans out, malformed datagrams counted, bounded work per poll, and no
// allocation in poll().
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "saflip/lidar_source/packet_lidar_source.hpp"
#include "saflip/ouster/ouster_packet.hpp"
#include "saflip/test/alloc_guard.hpp"
#include "saflip/velodyne/velodyne_encoder.hpp"

namespace {

namespace v = saflip::drivers::velodyne;
namespace o = saflip::drivers::ouster;
using saflip::drivers::lidar_source::OusterSource;
using saflip::drivers::lidar_source::VelodyneSource;

// Hands out queued datagrams in batches of at most `batch`, like a socket's recvmmsg. Pushing
// allocates; receive() only moves a cursor, so the source's own work can be guarded.
class QueueSource final : public saflip::hal::DatagramSource {
 public:
  explicit QueueSource(std::size_t batch) : batch_(batch) {}
  void push(std::vector<std::uint8_t> bytes, std::int64_t t_ns) { items_.push_back({std::move(bytes), t_ns}); }
  int receive() override {
    first_ = next_;
    count_ = std::min(batch_, items_.size() - next_);
    next_ += count_;
    ++calls;
    return static_cast<int>(count_);
  }
  [[nodiscard]] saflip::hal::Datagram datagram(std::size_t i) const override {
    const Item& it = items_[first_ + i];
    return {it.bytes, it.t_ns, 0, 0};
  }
  [[nodiscard]] std::size_t pending() const { return items_.size() - next_; }
  int calls = 0;

 private:
  struct Item {
    std::vector<std::uint8_t> bytes;
    std::int64_t t_ns;
  };
  std::size_t batch_;
  std::vector<Item> items_;
  std::size_t first_ = 0, count_ = 0, next_ = 0;
};

// One revolution and a bit of VLP-16 packets at 600 rpm: every ring sees 10 m + ring * 0.1 m.
std::vector<std::vector<std::uint8_t>> velodyne_revolutions(double revolutions) {
  const v::EncoderConfig cfg;
  const double step = v::azimuth_step_per_packet_cdeg(cfg);
  const auto packets = static_cast<std::size_t>(std::ceil(revolutions * 36000.0 / step));
  std::vector<float> ranges(24 * v::kLasers);
  std::vector<std::uint8_t> intensity(24 * v::kLasers, 50);
  for (std::size_t c = 0; c < 24; ++c) {
    for (std::size_t r = 0; r < 16; ++r) {
      ranges[c * 16 + r] = 10.0F + 0.1F * static_cast<float>(r);
    }
  }
  std::vector<std::vector<std::uint8_t>> out;
  double az = 0.0;
  double t_us = 1000.0;
  for (std::size_t k = 0; k < packets; ++k) {
    std::vector<std::uint8_t> bytes(v::kPacketBytes);
    EXPECT_TRUE(v::encode_ranges(cfg, static_cast<std::uint32_t>(t_us), az, ranges, intensity, {}, {},
                                 std::span<std::uint8_t, v::kPacketBytes>(bytes.data(), v::kPacketBytes)));
    out.push_back(std::move(bytes));
    az = std::fmod(az + step, 36000.0);
    t_us += v::packet_period_us(v::ReturnMode::kStrongest);
  }
  return out;
}

TEST(VelodyneSource, GivenEncodedPackets_WhenPolled_ThenScanWithEncodedRangesDelivered) {
  QueueSource q(32);
  VelodyneSource src;
  ASSERT_TRUE(src.init(v::ScanConfig{}, q));
  saflip::hal::LidarScan scan;
  ASSERT_TRUE(scan.init(src.rings(), src.max_columns()));
  std::int64_t t = 0;
  std::uint32_t scans = 0;
  std::uint32_t complete = 0;
  auto packets = velodyne_revolutions(2.2);
  for (std::size_t k = 0; k < packets.size(); ++k) {
    q.push(std::move(packets[k]), t += 1'327'104);
    // 50 Hz polling: about 15 packets arrive between two polls.
    if (k % 15 == 14 && src.poll(scan) == saflip::hal::LidarPoll::kScan) {
      ++scans;
      complete += scan.meta.complete ? 1U : 0U;
      EXPECT_EQ(scan.rings(), 16U);
      for (std::uint32_t r = 0; r < 16; ++r) {
        const std::size_t idx = scan.index(r, scan.columns() / 2);
        ASSERT_TRUE(scan.valid()[idx]);
        EXPECT_NEAR(scan.range_m()[idx], 10.0F + 0.1F * static_cast<float>(r), 0.002F);
      }
    }
  }
  // Packets start at azimuth 0: the first revolution ends at the first wrap, a whole second
  // revolution follows.
  EXPECT_GE(scans, 2U);
  EXPECT_GE(complete, 1U);
  EXPECT_EQ(src.source_counters().superseded_scans, 0U);
  EXPECT_EQ(src.counters().packets_decoded, src.counters().packets_received);
}

TEST(VelodyneSource, GivenMalformedDatagrams_WhenPolled_ThenCountedByReasonAndSkipped) {
  QueueSource q(8);
  VelodyneSource src;
  ASSERT_TRUE(src.init(v::ScanConfig{}, q));
  saflip::hal::LidarScan scan;
  ASSERT_TRUE(scan.init(src.rings(), src.max_columns()));
  auto good = velodyne_revolutions(0.1);
  q.push(std::vector<std::uint8_t>(1212, 0), 1);  // an Ouster-sized payload
  std::vector<std::uint8_t> bad_flag = good[0];
  bad_flag[0] = 0x00;
  q.push(bad_flag, 2);
  q.push({}, 3);
  q.push(good[1], 4);
  src.poll(scan);
  EXPECT_EQ(src.counters().dropped(saflip::hal::LidarDrop::kWrongSize), 2U);
  EXPECT_EQ(src.counters().dropped(saflip::hal::LidarDrop::kBadMarker), 1U);
  EXPECT_EQ(src.counters().packets_decoded, 1U);
}

TEST(VelodyneSource, GivenFlood_WhenPolled_ThenAtMostTheBatchLimitIsRead) {
  QueueSource q(4);
  VelodyneSource src;
  ASSERT_TRUE(src.init(v::ScanConfig{}, q, {3}));
  saflip::hal::LidarScan scan;
  ASSERT_TRUE(scan.init(src.rings(), src.max_columns()));
  for (auto& p : velodyne_revolutions(0.5)) {
    q.push(std::move(p), 0);
  }
  const std::size_t before = q.pending();
  src.poll(scan);
  EXPECT_EQ(q.calls, 3);
  EXPECT_EQ(before - q.pending(), 12U);
}

TEST(VelodyneSource, GivenInitialisedSource_WhenPolled_ThenNoAllocationNoPageFault) {
  QueueSource q(15);  // a 50 Hz poll's worth per batch, one batch per poll
  VelodyneSource src;
  ASSERT_TRUE(src.init(v::ScanConfig{}, q, {1}));
  saflip::hal::LidarScan scan;
  ASSERT_TRUE(scan.init(src.rings(), src.max_columns()));
  std::int64_t t = 0;
  for (auto& p : velodyne_revolutions(4.2)) {
    q.push(std::move(p), t += 1'327'104);
  }
  std::uint32_t scans = 0;
  while (scans < 2 && q.pending() > 0) {  // warm-up: both scan buffers and the output touched
    scans += src.poll(scan) == saflip::hal::LidarPoll::kScan ? 1U : 0U;
  }
  ASSERT_GT(q.pending(), 100U);
  saflip::test::AllocGuard guard;
  while (q.pending() > 0) {
    scans += src.poll(scan) == saflip::hal::LidarPoll::kScan ? 1U : 0U;
  }
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(guard.stop()));
  EXPECT_GE(scans, 4U);
  EXPECT_EQ(src.source_counters().superseded_scans, 0U);
}

o::SensorInfo ouster_info(std::uint32_t n, std::uint32_t w) {
  o::SensorInfo info;
  info.profile = o::Profile::kLegacy;
  info.pixels_per_column = n;
  info.columns_per_frame = w;
  info.column_window_last = w - 1;
  for (std::uint32_t b = 0; b < n; ++b) {
    info.beam_altitude_deg.push_back(16.6 - 33.2 * b / (n - 1));
    info.beam_azimuth_deg.push_back(b % 2 == 0 ? 1.5 : -1.5);
  }
  return info;
}

std::vector<std::vector<std::uint8_t>> ouster_frame(const o::SensorInfo& info, std::uint16_t frame_id) {
  const o::BeamOrder order = o::beam_order(info);
  const std::uint32_t n = info.pixels_per_column;
  const std::uint32_t cpp = info.columns_per_packet;
  std::vector<std::vector<std::uint8_t>> out;
  const std::size_t bytes = o::packet_format(info.profile, n, cpp).packet_bytes;
  for (std::uint32_t c0 = 0; c0 < info.columns_per_frame; c0 += cpp) {
    std::vector<o::ColumnInput> cols(cpp);
    std::vector<float> ranges(std::size_t{cpp} * n);
    std::vector<std::uint8_t> refl(std::size_t{cpp} * n, 7);
    for (std::uint32_t k = 0; k < cpp; ++k) {
      cols[k].measurement_id = static_cast<std::uint16_t>(c0 + k);
      cols[k].timestamp_ns = 1'000'000ULL * frame_id + 1000ULL * (c0 + k);
      for (std::uint32_t r = 0; r < n; ++r) {
        ranges[std::size_t{k} * n + r] = 5.0F + 0.25F * static_cast<float>(r);
      }
    }
    std::vector<std::uint8_t> pkt(bytes);
    EXPECT_TRUE(o::encode_packet(info, order, frame_id, cols, ranges, refl, pkt));
    out.push_back(std::move(pkt));
  }
  return out;
}

TEST(OusterSource, GivenEncodedFrames_WhenPolled_ThenOneCompleteScanPerFrame) {
  const o::SensorInfo info = ouster_info(32, 512);
  QueueSource q(32);
  OusterSource src;
  const char* what = nullptr;
  ASSERT_TRUE(src.init(info, q, what)) << what;
  saflip::hal::LidarScan scan;
  ASSERT_TRUE(scan.init(src.rings(), src.max_columns()));
  std::uint32_t complete = 0;
  for (std::uint16_t f = 1; f <= 3; ++f) {
    for (auto& p : ouster_frame(info, f)) {
      q.push(std::move(p), f);
    }
    if (src.poll(scan) == saflip::hal::LidarPoll::kScan && scan.meta.complete) {
      ++complete;
      EXPECT_EQ(scan.rings(), 32U);
      EXPECT_EQ(scan.columns(), 512U);
      EXPECT_NEAR(scan.range_m()[scan.index(31, 100)], 5.0F + 0.25F * 31.0F, 0.001F);
    }
  }
  EXPECT_EQ(complete, 3U);
  EXPECT_EQ(src.source_counters().superseded_scans, 0U);
  // Two frames arriving between polls: the newest is delivered, the older counted as superseded.
  for (std::uint16_t f = 4; f <= 5; ++f) {
    for (auto& p : ouster_frame(info, f)) {
      q.push(std::move(p), f);
    }
  }
  ASSERT_EQ(src.poll(scan), saflip::hal::LidarPoll::kScan);
  EXPECT_EQ(scan.meta.frame_id, 5U);
  EXPECT_EQ(src.source_counters().superseded_scans, 1U);
}

TEST(OusterSource, GivenMetadataThatDoesNotFit_WhenInit_ThenRefusedWithReason) {
  o::SensorInfo info = ouster_info(32, 512);
  info.beam_altitude_deg.pop_back();
  QueueSource q(1);
  OusterSource src;
  const char* what = nullptr;
  EXPECT_FALSE(src.init(info, q, what));
  ASSERT_NE(what, nullptr);
}

}  // namespace
