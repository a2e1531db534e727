#pragma once
// The byte pipe between saflip and the autopilot: UDP (udp_transport.hpp) or a serial line
// (serial_transport.hpp), behind one interface so MavlinkAutopilot cannot tell them apart.
//
// Thread context: one thread (the real-time one) calls receive(), chunk() and send(); none of
// them blocks or allocates. open()/close() of the implementations run at start-up.

#include <cstddef>
#include <cstdint>
#include <span>

namespace saflip::drivers::mavlink_link {

/// Bytes received in one piece: a whole UDP datagram (frames never continue into the next one)
/// or whatever one serial read returned (frames split anywhere).
struct RxChunk {
  std::span<const std::uint8_t> bytes;  // valid until the next receive()
  std::int64_t t_ns = 0;                // CLOCK_MONOTONIC receive time (kernel time for UDP)
  bool datagram = false;                // true: the parser resets at its end
  std::uint32_t src_ip = 0;             // host order; 0 for serial
  std::uint16_t src_port = 0;
};

struct TransportCounters {
  std::uint64_t chunks = 0;  // accepted
  std::uint64_t rx_bytes = 0;
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_bytes = 0;
  std::uint64_t tx_failed = 0;       // refused by the kernel (buffer full), or a short write
  std::uint64_t tx_no_peer = 0;      // UDP: nothing to send to yet (peer not configured nor learned)
  std::uint64_t foreign_source = 0;  // UDP: datagrams from another address than the peer's, refused
  std::uint64_t rx_errors = 0;       // receive system-call failures other than would-block
  std::uint64_t kernel_dropped = 0;  // UDP: socket overflow reported by the kernel (cumulative)
};

class Transport {
 public:
  virtual ~Transport() = default;
  /// Makes the next batch of received chunks readable with chunk(i). Returns how many (0:
  /// nothing waiting) or -1 on an error (counted). Never blocks or allocates.
  virtual int receive() = 0;
  /// The i-th chunk of the last batch, i < the count receive() returned. O(1).
  [[nodiscard]] virtual RxChunk chunk(std::size_t i) const = 0;
  /// Sends one frame; false when it could not go out (counted). Never blocks or allocates.
  virtual bool send(std::span<const std::uint8_t> frame) = 0;
  /// The autopilot's heartbeat came in `from` (a chunk of the last batch): a transport that
  /// learns its peer locks onto that source from now on and refuses the others. Returns true
  /// when this changed the peer. Serial ignores it.
  virtual bool learn_peer(const RxChunk& from) = 0;
  /// True when send() has somewhere to go.
  [[nodiscard]] virtual bool has_peer() const = 0;
  [[nodiscard]] virtual const TransportCounters& counters() const = 0;
};

}  // namespace saflip::drivers::mavlink_link
