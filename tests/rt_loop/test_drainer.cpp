// The non-real-time drainer (DESIGN 6): drains registered callbacks on its own thread until
// stopped, takes what was pushed before stop(), and a producer feeding it through a full ring
// drops and counts instead of waiting.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <thread>

#include "saflip/rt/drainer.hpp"
#include "saflip/rt/spsc_ring.hpp"

namespace {

using saflip::rt::NonRtDrainer;

TEST(NonRtDrainer, GivenCallbacks_WhenStartedAndStopped_ThenEachRanOnAnotherThreadInOrder) {
  NonRtDrainer drainer;
  const auto caller = std::this_thread::get_id();
  std::atomic<int> first{0};
  std::atomic<int> second{0};
  std::atomic<bool> same_thread{false};
  std::atomic<bool> ordered{true};
  ASSERT_TRUE(drainer.add([&] {
    same_thread = same_thread || std::this_thread::get_id() == caller;
    first.fetch_add(1);
  }));
  ASSERT_TRUE(drainer.add([&] {
    ordered = ordered && second.load() < first.load();
    second.fetch_add(1);
  }));
  ASSERT_TRUE(drainer.start(1'000'000));
  EXPECT_TRUE(drainer.running());
  EXPECT_FALSE(drainer.add([] {})) << "callbacks are fixed once the thread runs";
  EXPECT_FALSE(drainer.start(1'000'000));
  EXPECT_FALSE(drainer.drain_once()) << "never two drainers at once";
  while (drainer.rounds() < 3) {
    std::this_thread::yield();
  }
  drainer.stop();
  EXPECT_FALSE(drainer.running());
  EXPECT_FALSE(same_thread.load());
  EXPECT_TRUE(ordered.load());
  EXPECT_EQ(first.load(), second.load());
  EXPECT_EQ(static_cast<std::uint64_t>(first.load()), drainer.rounds());
  drainer.stop();  // idempotent
}

TEST(NonRtDrainer, GivenItemsPushedJustBeforeStop_ThenTheLastDrainTakesThem) {
  auto ring = std::make_unique<saflip::rt::SpscRing<int, 64>>();
  NonRtDrainer drainer;
  int drained = 0;  // written on the drainer thread only, read after join
  ASSERT_TRUE(drainer.add([&] {
    int v = 0;
    while (ring->try_pop(v)) {
      ++drained;
    }
  }));
  ASSERT_TRUE(drainer.start(1'000'000'000));  // 1 s: the periodic round will not come first
  for (int i = 0; i < 40; ++i) {
    ASSERT_TRUE(ring->try_push(i));
  }
  drainer.stop();
  EXPECT_EQ(drained, 40);
}

TEST(NonRtDrainer, GivenAFastProducerAndASmallRing_ThenProducerNeverWaitsAndEveryItemIsDrainedOrCounted) {
  auto ring = std::make_unique<saflip::rt::SpscRing<std::uint64_t, 8>>();
  NonRtDrainer drainer;
  std::uint64_t drained = 0;
  ASSERT_TRUE(drainer.add([&] {
    std::uint64_t v = 0;
    while (ring->try_pop(v)) {
      ++drained;
    }
  }));
  ASSERT_TRUE(drainer.start(1'000'000));
  constexpr std::uint64_t kItems = 100'000;
  std::uint64_t refused = 0;
  for (std::uint64_t i = 0; i < kItems; ++i) {
    refused += ring->try_push(i) ? 0U : 1U;  // never blocks: a full ring refuses
  }
  drainer.stop();
  EXPECT_GT(refused, 0U) << "a 1 ms drainer cannot keep an 8-slot ring from filling";
  EXPECT_EQ(ring->dropped(), refused);
  EXPECT_EQ(drained + refused, kItems);
}

TEST(NonRtDrainer, GivenNoThread_WhenDrainOnce_ThenCallbacksRunOnTheCaller) {
  NonRtDrainer drainer;
  int calls = 0;
  ASSERT_TRUE(drainer.add([&] { ++calls; }));
  EXPECT_FALSE(drainer.add(nullptr));
  EXPECT_TRUE(drainer.drain_once());
  EXPECT_TRUE(drainer.drain_once());
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(drainer.rounds(), 2U);
  EXPECT_FALSE(drainer.start(0));
}

}  // namespace
