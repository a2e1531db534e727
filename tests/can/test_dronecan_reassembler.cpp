// Receive side of the transport: malformed input is counted by reason and dropped, transfers from
// several nodes interleave, and reassembly allocates nothing.
#include <gtest/gtest.h>

#include <vector>

#include "golden_cases.hpp"
#include "saflip/dronecan/messages.hpp"
#include "saflip/dronecan/reassembler.hpp"
#include "saflip/test/alloc_guard.hpp"

namespace dc = saflip::drivers::can::dronecan;
using saflip::hal::CanFrame;

namespace {

const nlohmann::json& golden_case(const std::string& name) {
  for (const auto& c : saflip::test::can::golden().at("cases")) {
    if (c.at("name") == name) {
      return c;
    }
  }
  static const nlohmann::json none;
  ADD_FAILURE() << "no golden case " << name;
  return none;
}

std::vector<CanFrame> raw_imu_frames() {
  return saflip::test::can::golden_frames(golden_case("raw_imu_no_covariance"));
}

dc::Reassembler make_rx() {
  dc::Reassembler rx;
  EXPECT_TRUE(rx.add_type(dc::type_info<dc::RawImu>()));
  EXPECT_TRUE(rx.add_type(dc::type_info<dc::NodeStatus>()));
  return rx;
}

std::size_t feed(dc::Reassembler& rx, const std::vector<CanFrame>& frames) {
  std::size_t done = 0;
  dc::RxTransfer t;
  for (const auto& f : frames) {
    done += rx.accept(f, t) ? 1U : 0U;
  }
  return done;
}

// Only `reason` was counted, `n` times.
::testing::AssertionResult only_dropped(const dc::Reassembler& rx, dc::DropReason reason, std::uint64_t n) {
  if (rx.dropped(reason) != n || rx.dropped_total() != n) {
    return ::testing::AssertionFailure() << dc::drop_reason_name(reason) << "=" << rx.dropped(reason)
                                         << " total=" << rx.dropped_total() << ", expected " << n;
  }
  return ::testing::AssertionSuccess();
}

}  // namespace

TEST(Reassembler, GivenCorruptedPayloadByte_WhenReassembled_ThenBadCrcCounted) {
  auto rx = make_rx();
  auto frames = raw_imu_frames();
  frames[3].data[2] ^= 0x01U;
  EXPECT_EQ(feed(rx, frames), 0U);
  EXPECT_TRUE(only_dropped(rx, dc::DropReason::kBadCrc, 1));
}

TEST(Reassembler, GivenLostMiddleFrame_WhenReassembled_ThenWrongToggleCountedAndRestMissingStart) {
  auto rx = make_rx();
  auto frames = raw_imu_frames();
  frames.erase(frames.begin() + 2);
  EXPECT_EQ(feed(rx, frames), 0U);
  EXPECT_EQ(rx.dropped(dc::DropReason::kWrongToggle), 1U);
  EXPECT_EQ(rx.dropped(dc::DropReason::kMissingStart), 3U);  // frames after the broken one
  EXPECT_EQ(rx.slots_in_use(), 0U);
}

TEST(Reassembler, GivenMissingFirstFrame_WhenReassembled_ThenMissingStartForEachFrame) {
  auto rx = make_rx();
  auto frames = raw_imu_frames();
  frames.erase(frames.begin());
  EXPECT_EQ(feed(rx, frames), 0U);
  EXPECT_TRUE(only_dropped(rx, dc::DropReason::kMissingStart, 6));
}

TEST(Reassembler, GivenShortNonFinalFrame_WhenReassembled_ThenWrongDlc) {
  auto rx = make_rx();
  auto frames = raw_imu_frames();
  frames[2].data[6] = frames[2].data[7];  // move the tail one byte in: DLC 7 in the middle
  frames[2].len = 7;
  EXPECT_EQ(feed(rx, frames), 0U);
  EXPECT_EQ(rx.dropped(dc::DropReason::kWrongDlc), 1U);
  CanFrame empty = frames[0];
  empty.len = 0;
  dc::RxTransfer t;
  EXPECT_FALSE(rx.accept(empty, t));
  EXPECT_EQ(rx.dropped(dc::DropReason::kWrongDlc), 2U);
}

TEST(Reassembler, GivenTooManyFrames_WhenReassembled_ThenOverlong) {
  auto rx = make_rx();
  const auto one = raw_imu_frames();
  std::vector<CanFrame> frames(one.begin(), one.end() - 1);
  // Keep going with full frames and alternating toggles past RawIMU's 120 bytes.
  bool toggle = (frames.size() % 2) == 1;
  for (int k = 0; k < 14; ++k) {
    CanFrame f = one[1];
    f.data[7] = static_cast<std::uint8_t>((toggle ? 0x20U : 0U) | 5U);
    toggle = !toggle;
    frames.push_back(f);
  }
  EXPECT_EQ(feed(rx, frames), 0U);
  EXPECT_EQ(rx.dropped(dc::DropReason::kOverlong), 1U);
}

TEST(Reassembler, GivenUnknownTypeServiceAndStandardFrames_WhenAccepted_ThenCountedOncePerTransfer) {
  dc::Reassembler rx;
  ASSERT_TRUE(rx.add_type(dc::type_info<dc::NodeStatus>()));
  auto frames = raw_imu_frames();  // RawIMU not registered here
  EXPECT_EQ(feed(rx, frames), 0U);
  EXPECT_EQ(rx.dropped(dc::DropReason::kUnknownType), 1U);
  CanFrame std_frame = frames[0];
  std_frame.extended = false;
  dc::RxTransfer t;
  EXPECT_FALSE(rx.accept(std_frame, t));
  EXPECT_EQ(rx.dropped(dc::DropReason::kNotDroneCan), 1U);
  CanFrame service = frames[0];
  service.id |= 0x80U;
  service.data[7] = 0xC0;
  EXPECT_FALSE(rx.accept(service, t));
  EXPECT_EQ(rx.dropped(dc::DropReason::kUnknownType), 2U);
}

TEST(Reassembler, GivenStalledTransfer_WhenTwoSecondsPass_ThenTimeoutCountedAndSlotFreed) {
  auto rx = make_rx();
  auto frames = raw_imu_frames();
  dc::RxTransfer t;
  EXPECT_FALSE(rx.accept(frames[0], t));
  EXPECT_EQ(rx.slots_in_use(), 1U);
  rx.expire(frames[0].t_ns + dc::kTransferTimeoutNs);
  EXPECT_EQ(rx.slots_in_use(), 1U);  // exactly 2 s is still in time
  rx.expire(frames[0].t_ns + dc::kTransferTimeoutNs + 1);
  EXPECT_EQ(rx.slots_in_use(), 0U);
  EXPECT_TRUE(only_dropped(rx, dc::DropReason::kTimeout, 1));
}

TEST(Reassembler, GivenNewStartBeforeEnd_WhenReassembled_ThenOldAbandonedAndNewCompletes) {
  auto rx = make_rx();
  const auto frames = raw_imu_frames();
  std::vector<CanFrame> seq(frames.begin(), frames.begin() + 3);
  seq.insert(seq.end(), frames.begin(), frames.end());
  EXPECT_EQ(feed(rx, seq), 1U);
  EXPECT_TRUE(only_dropped(rx, dc::DropReason::kAbandoned, 1));
}

TEST(Reassembler, GivenStartWithToggleSet_WhenAccepted_ThenWrongToggle) {
  auto rx = make_rx();
  auto frames = raw_imu_frames();
  frames[0].data[7] |= 0x20U;
  dc::RxTransfer t;
  EXPECT_FALSE(rx.accept(frames[0], t));
  EXPECT_EQ(rx.dropped(dc::DropReason::kWrongToggle), 1U);
}

TEST(Reassembler, GivenTwoNodesInterleaved_WhenReassembled_ThenBothComplete) {
  auto rx = make_rx();
  const auto a = raw_imu_frames();
  auto b = a;
  for (auto& f : b) {
    f.id = (f.id & ~0x7FU) | 11U;
  }
  std::vector<CanFrame> seq;
  for (std::size_t i = 0; i < a.size(); ++i) {
    seq.push_back(a[i]);
    seq.push_back(b[i]);
  }
  EXPECT_EQ(feed(rx, seq), 2U);
  EXPECT_EQ(rx.dropped_total(), 0U);
}

TEST(Reassembler, GivenMoreConcurrentTransfersThanSlots_WhenStarted_ThenNoFreeSlotCounted) {
  auto rx = make_rx();
  const auto a = raw_imu_frames();
  dc::RxTransfer t;
  for (std::uint32_t node = 1; node <= dc::Reassembler::kSlots + 1; ++node) {
    CanFrame f = a[0];
    f.id = (f.id & ~0x7FU) | node;
    EXPECT_FALSE(rx.accept(f, t));
  }
  EXPECT_TRUE(only_dropped(rx, dc::DropReason::kNoFreeSlot, 1));
}

TEST(Reassembler, GivenWarmReassembler_WhenAcceptingTransfersAndGarbage_ThenNoAllocation) {
  auto rx = make_rx();
  auto frames = raw_imu_frames();
  auto bad = frames;
  bad[1].data[0] ^= 0xFFU;
  const auto run = [&] { return feed(rx, frames) + feed(rx, bad); };
  ASSERT_EQ(run(), 1U);
  saflip::test::AllocGuard guard;
  const std::size_t done = run();
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(guard.stop()));
  EXPECT_EQ(done, 1U);
  EXPECT_EQ(rx.dropped(dc::DropReason::kBadCrc), 2U);
}
