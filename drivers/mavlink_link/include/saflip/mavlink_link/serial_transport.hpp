#pragma once
// MAVLink over a serial line (e.g. /dev/ttyACM0, /dev/ttyS1 to the autopilot's TELEM port):
// termios raw mode, 8N1, no flow control unless asked, a configured baud rate, non-blocking
// reads and writes. Frames may be split anywhere between reads; the parser reassembles them.
// open() allocates the read buffer; nothing after it.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "saflip/mavlink_link/transport.hpp"

namespace saflip::drivers::mavlink_link {

struct SerialTransportConfig {
  std::string device = "/dev/ttyACM0";
  std::uint32_t baud = 921600;      // one of the termios rates (9600 .. 4000000)
  bool flow_control = false;        // RTS/CTS
  std::uint32_t read_bytes = 4096;  // per read(); up to 4 reads per receive()
};

/// True when `baud` is a rate termios can set (for configuration checks).
[[nodiscard]] bool serial_baud_supported(std::uint32_t baud);

class SerialTransport final : public Transport {
 public:
  static constexpr std::size_t kReadsPerReceive = 4;
  SerialTransport() = default;
  SerialTransport(const SerialTransport&) = delete;
  SerialTransport& operator=(const SerialTransport&) = delete;
  ~SerialTransport() override;

  /// Opens and configures the device; false with `error` naming the device or baud and why.
  bool open(const SerialTransportConfig& cfg, std::string& error);
  void close();

  int receive() override;
  [[nodiscard]] RxChunk chunk(std::size_t i) const override { return chunks_[i]; }
  bool send(std::span<const std::uint8_t> frame) override;
  bool learn_peer(const RxChunk& /*from*/) override { return false; }
  [[nodiscard]] bool has_peer() const override { return fd_ >= 0; }
  [[nodiscard]] const TransportCounters& counters() const override { return counters_; }
  [[nodiscard]] int fd() const { return fd_; }

 private:
  int fd_ = -1;
  std::vector<std::uint8_t> buffer_;
  std::array<RxChunk, kReadsPerReceive> chunks_{};
  std::uint32_t read_bytes_ = 0;
  TransportCounters counters_{};
};

}  // namespace saflip::drivers::mavlink_link
