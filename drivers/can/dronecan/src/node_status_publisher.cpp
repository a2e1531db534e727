#include "saflip/dronecan/node_status_publisher.hpp"

#include <algorithm>
#include <array>

#include "saflip/dronecan/crc.hpp"
#include "saflip/dronecan/transport.hpp"

namespace saflip::drivers::can::dronecan {

int NodeStatusPublisher::poll(std::int64_t now_ns, hal::CanBus& bus, NodeStatus status) {
  if (now_ns < next_ns_) {
    return 0;
  }
  status.uptime_sec = static_cast<std::uint32_t>((now_ns - start_ns_) / 1'000'000'000);
  std::array<std::uint8_t, NodeStatus::kMaxBytes> payload{};
  const std::size_t len = encode(status, payload);
  std::array<hal::CanFrame, 1> frame{};
  const MessageHeader header{kPriorityLow, NodeStatus::kId, node_id_, transfer_id_};
  if (len == 0 || encode_message_transfer(header, 0, std::span(payload.data(), len), frame) != 1) {
    ++send_failures_;
    return -1;
  }
  const int rc = bus.send(frame[0]);
  if (rc > 0) {
    ++sent_;
    transfer_id_ = static_cast<std::uint8_t>((transfer_id_ + 1U) & 0x1FU);
    // Keep the cadence without bursts after a stall: the next one is due a period from now.
    next_ns_ = std::max(next_ns_ + period_ns_, now_ns);
  } else {
    ++send_failures_;
  }
  return rc;
}

}  // namespace saflip::drivers::can::dronecan
