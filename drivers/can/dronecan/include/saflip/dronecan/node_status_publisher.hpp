#pragma once
// Publishes uavcan.protocol.NodeStatus for one local node at a fixed period (DroneCAN's only
// mandatory message; saflip and the simulated IMU both announce themselves with it).
// No allocation; O(1) per call; the thread that owns the bus.

#include <cstdint>

#include "saflip/dronecan/messages.hpp"
#include "saflip/hal/can.hpp"

namespace saflip::drivers::can::dronecan {

class NodeStatusPublisher {
 public:
  static constexpr std::int64_t kDefaultPeriodNs = 1'000'000'000;

  NodeStatusPublisher(std::uint8_t node_id, std::int64_t start_ns, std::int64_t period_ns = kDefaultPeriodNs)
      : node_id_(node_id), start_ns_(start_ns), period_ns_(period_ns), next_ns_(start_ns) {}

  /// Sends NodeStatus when a period has elapsed. `status.uptime_sec` is filled in from start_ns.
  /// Returns the bus's send result (1 sent, 0 no space, < 0 error) or 0 when not due; a frame
  /// that found no space is retried at the next call.
  int poll(std::int64_t now_ns, hal::CanBus& bus, NodeStatus status);

  [[nodiscard]] std::uint64_t sent() const { return sent_; }
  [[nodiscard]] std::uint64_t send_failures() const { return send_failures_; }

 private:
  std::uint8_t node_id_;
  std::int64_t start_ns_;
  std::int64_t period_ns_;
  std::int64_t next_ns_;
  std::uint8_t transfer_id_ = 0;
  std::uint64_t sent_ = 0;
  std::uint64_t send_failures_ = 0;
};

}  // namespace saflip::drivers::can::dronecan
