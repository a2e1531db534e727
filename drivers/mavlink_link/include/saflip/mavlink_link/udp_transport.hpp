#pragma once
// MAVLink over UDP: a non-blocking socket bound to a local port, received in recvmmsg batches
// with kernel timestamps (drivers/net's UdpReceiver), sent from the same socket so the
// autopilot's replies come back to it. The autopilot's address is configured, or learned from
// the source of its first heartbeat (PX4 and ArduPilot both answer the address they hear from);
// datagrams from any other source are refused and counted. open() allocates; nothing after it.

#include <cstdint>
#include <string>
#include <vector>

#include "saflip/mavlink_link/transport.hpp"
#include "saflip/net/udp_receiver.hpp"

namespace saflip::drivers::mavlink_link {

struct UdpTransportConfig {
  std::string bind_address = "0.0.0.0";  // dotted IPv4
  std::uint16_t local_port = 14540;      // PX4's default offboard port; 0: the kernel picks
  std::string peer_address;              // empty: learned from the autopilot's first heartbeat
  std::uint16_t peer_port = 0;           // with peer_address
  std::uint32_t batch = 32;              // datagrams per recvmmsg
};

class UdpTransport final : public Transport {
 public:
  UdpTransport() = default;
  /// Binds the socket; false with `error` naming the setting and why. Start-up only.
  bool open(const UdpTransportConfig& cfg, std::string& error);
  void close() { rx_.close(); }

  int receive() override;
  [[nodiscard]] RxChunk chunk(std::size_t i) const override { return chunks_[i]; }
  bool send(std::span<const std::uint8_t> frame) override;
  bool learn_peer(const RxChunk& from) override;
  [[nodiscard]] bool has_peer() const override { return peer_ip_ != 0; }
  [[nodiscard]] const TransportCounters& counters() const override { return counters_; }

  [[nodiscard]] std::uint16_t local_port() const { return rx_.local_port(); }
  [[nodiscard]] std::uint32_t peer_ip() const { return peer_ip_; }  // host order, 0: none
  [[nodiscard]] std::uint16_t peer_port() const { return peer_port_; }
  [[nodiscard]] bool peer_configured() const { return configured_; }
  [[nodiscard]] const std::vector<std::string>& warnings() const { return rx_.warnings(); }

 private:
  net::UdpReceiver rx_;
  std::vector<RxChunk> chunks_;
  std::uint32_t peer_ip_ = 0;  // host order
  std::uint16_t peer_port_ = 0;
  bool configured_ = false;
  TransportCounters counters_{};
};

}  // namespace saflip::drivers::mavlink_link
