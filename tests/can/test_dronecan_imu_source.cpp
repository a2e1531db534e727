// The DroneCAN IMU source over an in-memory bus: FRD -> FLU, the configured node only, lost
// transfers from transfer-ID gaps, NodeStatus health, staleness, own NodeStatus, no allocation.
#include <gtest/gtest.h>

#include <array>
#include <deque>
#include <vector>

#include "saflip/can_imu/dronecan_imu_source.hpp"
#include "saflip/dronecan/crc.hpp"
#include "saflip/dronecan/transport.hpp"
#include "saflip/test/alloc_guard.hpp"

namespace dc = saflip::drivers::can::dronecan;
namespace hal = saflip::hal;

namespace {

// Preallocated in-memory bus: frames pushed by the test, sent frames recorded.
class FakeBus final : public hal::CanBus {
 public:
  FakeBus() { sent.reserve(64); }
  int send(const hal::CanFrame& f) override {
    if (sent.size() == sent.capacity()) {
      return 0;
    }
    sent.push_back(f);
    return 1;
  }
  int receive(std::span<hal::CanFrame> out) override {
    std::size_t n = 0;
    while (n < out.size() && head < rx.size()) {
      out[n++] = rx[head++];
    }
    return static_cast<int>(n);
  }
  [[nodiscard]] bool fd_enabled() const override { return false; }
  [[nodiscard]] hal::CanBusHealth health() const override { return {}; }

  std::vector<hal::CanFrame> rx;
  std::size_t head = 0;
  std::vector<hal::CanFrame> sent;
};

template <typename Msg>
void publish(FakeBus& bus, const Msg& m, std::uint8_t node, std::uint8_t tid, std::int64_t t_ns) {
  std::array<std::uint8_t, 128> payload{};
  const std::size_t len = dc::encode(m, payload);
  ASSERT_GT(len, 0U);
  std::array<hal::CanFrame, 20> frames{};
  const std::size_t n = dc::encode_message_transfer({8, Msg::kId, node, tid}, dc::crc_seed(Msg::kSignature),
                                                    std::span(payload.data(), len), frames);
  ASSERT_GT(n, 0U);
  for (std::size_t i = 0; i < n; ++i) {
    frames[i].t_ns = t_ns;
    bus.rx.push_back(frames[i]);
  }
}

dc::RawImu imu_frd() {
  dc::RawImu m;
  m.rate_gyro_latest = {0.5F, 0.25F, -1.0F};      // FRD
  m.accelerometer_latest = {1.0F, 2.0F, -9.75F};  // FRD: level, specific force points up
  return m;
}

constexpr std::int64_t kMs = 1'000'000;

}  // namespace

TEST(DroneCanImuSource, GivenRawImuFrd_WhenPolled_ThenSampleIsFluWithReceiveTime) {
  FakeBus bus;
  dc::DroneCanImuSource src(bus, {.imu_node_id = 10}, 0);
  publish(bus, imu_frd(), 10, 0, 5 * kMs);
  std::array<hal::ImuSample, 4> out{};
  ASSERT_EQ(src.poll(6 * kMs, out), 1U);
  EXPECT_EQ(out[0].t_ns, 5 * kMs);
  EXPECT_EQ(out[0].omega_flu_rad_s, Eigen::Vector3d(0.5, -0.25, 1.0));
  EXPECT_EQ(out[0].f_flu_m_s2, Eigen::Vector3d(1.0, -2.0, 9.75));
  // No NodeStatus yet: usable with a warning.
  EXPECT_EQ(src.status(6 * kMs).health, hal::ImuHealth::kWarning);
}

TEST(DroneCanImuSource, GivenOtherNodeAndTidGaps_WhenPolled_ThenOnlyConfiguredNodeAndLossCounted) {
  FakeBus bus;
  dc::DroneCanImuSource src(bus, {.imu_node_id = 10}, 0);
  publish(bus, imu_frd(), 11, 0, 1 * kMs);  // another node
  publish(bus, imu_frd(), 10, 30, 2 * kMs);
  publish(bus, imu_frd(), 10, 31, 3 * kMs);
  publish(bus, imu_frd(), 10, 2, 4 * kMs);  // wraps; 0 and 1 lost
  std::array<hal::ImuSample, 8> out{};
  EXPECT_EQ(src.poll(5 * kMs, out), 3U);
  EXPECT_EQ(src.counters().other_nodes, 1U);
  EXPECT_EQ(src.counters().lost_transfers, 2U);
  EXPECT_EQ(src.status(5 * kMs).dropped, 2U);
}

TEST(DroneCanImuSource, GivenNodeStatusAndSilence_WhenTimePasses_ThenHealthFollowsNodeThenStale) {
  FakeBus bus;
  dc::DroneCanImuSource src(bus, {.imu_node_id = 10, .stale_after_ns = 50 * kMs}, 0);
  std::array<hal::ImuSample, 8> out{};
  EXPECT_EQ(src.status(0).health, hal::ImuHealth::kNoData);
  dc::NodeStatus ns;
  ns.health = dc::NodeStatus::kHealthError;
  publish(bus, ns, 10, 0, 1 * kMs);
  publish(bus, imu_frd(), 10, 0, 2 * kMs);
  ASSERT_EQ(src.poll(3 * kMs, out), 1U);
  EXPECT_EQ(out[0].health, hal::ImuHealth::kError);
  EXPECT_EQ(src.status(3 * kMs).health, hal::ImuHealth::kError);
  EXPECT_EQ(src.status(52 * kMs).health, hal::ImuHealth::kError);  // exactly at the limit: fresh
  EXPECT_EQ(src.status(53 * kMs).health, hal::ImuHealth::kStale);
}

TEST(DroneCanImuSource, GivenOwnNodeId_WhenPolledOverTime_ThenNodeStatusPublishedOncePerSecond) {
  FakeBus bus;
  dc::DroneCanImuSource src(bus, {.imu_node_id = 10, .own_node_id = 42}, 0);
  std::array<hal::ImuSample, 8> out{};
  for (std::int64_t t = 0; t <= 2500 * kMs; t += 100 * kMs) {
    (void)src.poll(t, out);
  }
  ASSERT_EQ(bus.sent.size(), 3U);  // at 0, 1 s and 2 s
  EXPECT_EQ(bus.sent[2].id, dc::message_can_id(dc::kPriorityLow, dc::NodeStatus::kId, 42));
  dc::NodeStatus ns;
  ASSERT_TRUE(dc::decode(std::span(bus.sent[2].data.data(), bus.sent[2].len - 1U), ns));
  EXPECT_EQ(ns.uptime_sec, 2U);
  EXPECT_EQ(bus.sent[2].data[bus.sent[2].len - 1U] & 0x1FU, 2U);  // transfer id counts
}

TEST(DroneCanImuSource, GivenWarmSource_WhenPollingTransfers_ThenNoAllocation) {
  FakeBus bus;
  bus.rx.reserve(400);
  dc::DroneCanImuSource src(bus, {.imu_node_id = 10, .own_node_id = 42}, 0);
  for (std::uint8_t k = 0; k < 20; ++k) {
    publish(bus, imu_frd(), 10, k, k * kMs);
  }
  std::array<hal::ImuSample, 8> out{};
  ASSERT_EQ(src.poll(0, std::span(out.data(), 1)), 1U);  // warm up
  saflip::test::AllocGuard guard;
  std::size_t got = 0;
  for (int i = 0; i < 5; ++i) {
    got += src.poll(30 * kMs, out);
  }
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(guard.stop()));
  EXPECT_EQ(got, 19U);
}
