#pragma once
// Single-producer single-consumer ring for handing telemetry from the real-time thread to a
// non-real-time one (DESIGN 6). Lock-free and wait-free on both sides; a full ring drops the new
// item and counts it, so the producer never blocks or waits for the consumer.
//
// Storage is inline (Capacity slots, a power of two): no allocation ever. T must destroy
// trivially: fixed-size value types (PODs, fixed-size Eigen vectors), never
// types that own heap memory.
//
// Threading: exactly one thread calls try_push, exactly one (other) thread calls try_pop.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <new>
#include <type_traits>

namespace saflip::rt {

template <typename T, std::size_t Capacity>
class SpscRing {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "capacity must be a power of two");
  static_assert(std::is_trivially_destructible_v<T>,
                "slots are copied on the real-time thread: fixed-size value types only");

 public:
  /// Producer side. Copies `item` in; false (and one more dropped()) when the ring is full.
  /// O(sizeof(T)), no allocation.
  bool try_push(const T& item) {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= Capacity) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[head & (Capacity - 1)] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Consumer side. Copies the oldest item out; false when empty. O(sizeof(T)).
  bool try_pop(T& out) {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) {
      return false;
    }
    out = slots_[tail & (Capacity - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Items pushed and not yet popped (a snapshot; exact only on one side's own thread).
  [[nodiscard]] std::size_t size() const {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire));
  }
  /// Items refused because the ring was full, since construction.
  [[nodiscard]] std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  static constexpr std::size_t capacity() { return Capacity; }

 private:
  // Head and tail on their own cache lines: the two threads never write the same line.
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  alignas(64) std::atomic<std::uint64_t> dropped_{0};
  T slots_[Capacity]{};
};

}  // namespace saflip::rt
