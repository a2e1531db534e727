#pragma once
// In-memory links between the simulator's devices and the flight software (DESIGN 7): they stand
// where a UDP socket and a CAN interface stand on the vehicle, so the firmware's own decoders
// (hal::DatagramSource, hal::CanBus) read what the simulated devices wrote, byte for byte.
//
// Both are fixed-capacity rings sized at construction: the device side drops (and counts) when
// the flight software falls behind, as a kernel socket buffer would. No allocation after
// construction. One thread (the simulator runs devices and the flight cycle in turn).

#include <cstdint>
#include <span>
#include <vector>

#include "saflip/hal/can.hpp"
#include "saflip/hal/datagram.hpp"

namespace saflip::sim {

class MemoryDatagramLink final : public hal::DatagramSource {
 public:
  /// `slots` datagrams of at most `max_bytes` each; `batch` datagrams per receive().
  MemoryDatagramLink(std::size_t slots, std::size_t max_bytes, std::size_t batch);

  /// Device side: queues a copy of `payload` received at t_ns. False (counted) when full or too
  /// long. O(payload).
  bool send(std::span<const std::uint8_t> payload, std::int64_t t_ns);

  int receive() override;
  [[nodiscard]] hal::Datagram datagram(std::size_t i) const override;

  [[nodiscard]] std::uint64_t dropped() const { return dropped_; }
  [[nodiscard]] std::uint64_t sent() const { return sent_; }
  [[nodiscard]] std::size_t pending() const { return static_cast<std::size_t>(head_ - tail_); }

 private:
  std::size_t slots_, max_bytes_, batch_;
  std::vector<std::uint8_t> bytes_;
  std::vector<std::size_t> lengths_;
  std::vector<std::int64_t> times_;
  std::uint64_t head_ = 0, tail_ = 0;  // tail_ advances when the next batch is taken
  std::uint64_t batch_first_ = 0;
  std::size_t batch_count_ = 0;
  std::uint64_t dropped_ = 0, sent_ = 0;
};

/// A CAN bus with two ends: what one end sends the other receives (the simulated IMU node on
/// one end, saflip's DroneCAN driver on the other), in order.
class MemoryCanBus {
 public:
  explicit MemoryCanBus(std::size_t capacity);

  class End final : public hal::CanBus {
   public:
    int send(const hal::CanFrame& frame) override;
    int receive(std::span<hal::CanFrame> out) override;
    [[nodiscard]] bool fd_enabled() const override { return false; }
    [[nodiscard]] hal::CanBusHealth health() const override { return health_; }
    /// The simulator's clock at this end: a frame sent to this end is stamped with it when it is
    /// sent (the bus delivers at once), as the kernel stamps a frame when it arrives - not when
    /// the flight software gets round to reading it, which would give every sample of a cycle
    /// one stamp and leave the deskew's rate integration no time between them.
    void set_time(std::int64_t t_ns) { t_ns_ = t_ns; }

   private:
    friend class MemoryCanBus;
    MemoryCanBus* bus_ = nullptr;
    int side_ = 0;
    std::int64_t t_ns_ = 0;
    hal::CanBusHealth health_{};
  };

  End& a() { return a_; }
  End& b() { return b_; }

 private:
  struct Queue {
    std::vector<hal::CanFrame> frames;
    std::uint64_t head = 0, tail = 0;
  };
  std::size_t capacity_;
  Queue to_a_, to_b_;
  End a_, b_;
};

}  // namespace saflip::sim
