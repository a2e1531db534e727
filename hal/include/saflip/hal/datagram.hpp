#pragma once
// Datagram source interface (DESIGN 2, 5): what a LiDAR driver reads packets from. A UDP socket
// on the flight computer, an in-memory link in the simulator, a capture file in a tool: the
// decoders above it cannot tell them apart.

#include <cstddef>
#include <cstdint>
#include <span>

namespace saflip::hal {

struct Datagram {
  std::span<const std::uint8_t> payload;  // valid until the next receive()
  std::int64_t t_ns = 0;                  // receive time on CLOCK_MONOTONIC
  std::uint32_t src_ip = 0;               // host order; 0 when not from a network
  std::uint16_t src_port = 0;
};

class DatagramSource {
 public:
  virtual ~DatagramSource() = default;
  /// Makes the next batch of received datagrams readable with datagram(i). Returns how many
  /// (0: nothing waiting), or -1 on a source error. Never blocks or allocates; real-time thread.
  virtual int receive() = 0;
  /// The i-th datagram of the last batch, i < the count receive() returned. O(1).
  [[nodiscard]] virtual Datagram datagram(std::size_t i) const = 0;
};

}  // namespace saflip::hal
