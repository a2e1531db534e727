// The telemetry hand-off must keep order, never block the producer, count what it drops, and
// allocate nothing (DESIGN 6).
#include <gtest/gtest.h>

#include <memory>
#include <thread>

#include "saflip/rt/spsc_ring.hpp"
#include "saflip/test/alloc_guard.hpp"

namespace {

struct Item {
  std::uint64_t seq;
  double payload[6];
};

TEST(SpscRing, GivenFullRing_WhenPushed_ThenRefusedAndCounted) {
  saflip::rt::SpscRing<int, 4> ring;
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(ring.try_push(i));
  }
  EXPECT_FALSE(ring.try_push(99));
  EXPECT_EQ(ring.dropped(), 1U);
  int v = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.try_pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(ring.try_pop(v));
  EXPECT_EQ(ring.size(), 0U);
}

TEST(SpscRing, GivenProducerAndConsumerThreads_WhenStreaming_ThenOrderKeptAndNothingLostButDrops) {
  auto ring = std::make_unique<saflip::rt::SpscRing<Item, 64>>();
  constexpr std::uint64_t kItems = 200'000;
  std::uint64_t received = 0;
  std::uint64_t last = 0;
  bool ordered = true;
  std::atomic<bool> done{false};
  std::thread consumer([&] {
    Item it{};
    while (true) {
      if (ring->try_pop(it)) {
        ordered = ordered && (received == 0 || it.seq > last) && it.payload[5] == static_cast<double>(it.seq);
        last = it.seq;
        ++received;
      } else if (done.load(std::memory_order_acquire) && ring->size() == 0) {
        break;
      }
    }
  });
  std::uint64_t refused = 0;
  for (std::uint64_t i = 1; i <= kItems; ++i) {
    Item it{};
    it.seq = i;
    it.payload[5] = static_cast<double>(i);
    if (!ring->try_push(it)) {
      ++refused;
    }
  }
  done.store(true, std::memory_order_release);
  consumer.join();
  EXPECT_TRUE(ordered);
  EXPECT_EQ(received + refused, kItems);
  EXPECT_EQ(ring->dropped(), refused);
}

TEST(SpscRing, GivenRing_WhenPushedAndPopped_ThenNoAllocationNoPageFault) {
  auto ring = std::make_unique<saflip::rt::SpscRing<Item, 128>>();
  Item it{};
  for (int i = 0; i < 256; ++i) {  // touch every slot once
    ring->try_push(it);
    ring->try_pop(it);
  }
  saflip::test::AllocGuard guard;
  for (std::uint64_t i = 0; i < 10'000; ++i) {
    it.seq = i;
    ring->try_push(it);
    if (i % 3 != 0) {
      ring->try_pop(it);
    }
  }
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(guard.stop()));
}

}  // namespace
