#pragma once
// Non-blocking UDP receive for sensor streams (DESIGN 5): one recvmmsg() batch per call, kernel
// receive timestamps mapped to CLOCK_MONOTONIC, a receive buffer of several MB (the Linux default,
// ~212 KB, holds about 16 Ouster packets), bind to a configured address and port, accept only a
// configured source address, optional IPv4 multicast join, and counters by drop reason.
//
// Pure codecs never see this class: it hands out payload views, the caller decodes them.
// open() allocates the batch buffers and makes the system calls; receive() does neither
// allocation nor blocking. One thread owns a receiver.

#include <netinet/in.h>
#include <sys/socket.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "saflip/hal/datagram.hpp"
#include "saflip/linux/unique_fd.hpp"

namespace saflip::drivers::net {

struct UdpConfig {
  std::string bind_address = "0.0.0.0";  // dotted IPv4
  std::uint16_t port = 0;                // 0: the kernel picks one (see local_port())
  std::string source_address;            // empty: any sender; else only datagrams from it
  std::string multicast_group;           // empty: none; else joined on multicast_interface
  std::string multicast_interface = "0.0.0.0";
  int receive_buffer_bytes = 8 * 1024 * 1024;
  bool force_receive_buffer = true;          // try SO_RCVBUFFORCE (CAP_NET_ADMIN) when rmem_max caps it
  std::uint32_t batch = 32;                  // datagrams per recvmmsg
  std::uint32_t max_datagram_bytes = 65536;  // larger datagrams are counted as truncated
};

struct UdpCounters {
  std::uint64_t datagrams = 0;  // accepted
  std::uint64_t bytes = 0;
  std::uint64_t calls = 0;         // recvmmsg calls
  std::uint64_t wrong_source = 0;  // dropped: sender is not source_address
  std::uint64_t truncated = 0;     // dropped: longer than max_datagram_bytes
  // Socket overflow reported by the kernel (SO_RXQ_OVFL, cumulative); it arrives with the next
  // datagram queued after the drops.
  std::uint64_t kernel_dropped = 0;
  std::uint64_t errors = 0;              // recvmmsg failures other than would-block
  std::uint64_t missing_timestamps = 0;  // no kernel timestamp: receive time used instead
};

/// One received datagram: payload view (valid until the next receive()), kernel receive time on
/// CLOCK_MONOTONIC, sender address in host order.
using Received = hal::Datagram;

/// The flight computer's hal::DatagramSource: plug it into drivers/lidar_source's Velodyne and
/// Ouster sources.
class UdpReceiver final : public hal::DatagramSource {
 public:
  UdpReceiver() = default;
  UdpReceiver(const UdpReceiver&) = delete;
  UdpReceiver& operator=(const UdpReceiver&) = delete;
  ~UdpReceiver() override;

  /// Opens, configures and binds the socket; allocates batch buffers. Start-up only. Returns false
  /// with `error` naming the setting and the system error. Non-fatal problems (a capped receive
  /// buffer) are added to warnings().
  bool open(const UdpConfig& cfg, std::string& error);
  void close();

  /// One non-blocking recvmmsg batch. Returns the number of accepted datagrams now readable with
  /// datagram(i) (0 when nothing was waiting or all were dropped), or -1 on a socket error
  /// (counted). No allocation; O(batch). Real-time thread.
  int receive() override;
  [[nodiscard]] Received datagram(std::size_t i) const override { return received_[i]; }

  [[nodiscard]] const UdpCounters& counters() const { return counters_; }
  [[nodiscard]] const std::vector<std::string>& warnings() const { return warnings_; }
  [[nodiscard]] std::uint16_t local_port() const { return local_port_; }
  [[nodiscard]] int receive_buffer_bytes() const { return rcvbuf_bytes_; }  // as the kernel reports it
  [[nodiscard]] int fd() const { return fd_.get(); }

 private:
  linux::UniqueFd fd_;
  UdpConfig cfg_{};
  std::uint32_t source_ip_ = 0;  // network order; 0 = any
  std::uint16_t local_port_ = 0;
  int rcvbuf_bytes_ = 0;
  std::vector<std::uint8_t> buffers_;
  std::vector<std::uint8_t> controls_;
  std::vector<mmsghdr> msgs_;
  std::vector<iovec> iovs_;
  std::vector<sockaddr_in> addrs_;
  std::vector<Received> received_;
  UdpCounters counters_{};
  std::vector<std::string> warnings_;
};

/// Blocking-free UDP sender for the simulator's devices and tests. open() allocates nothing
/// after the socket; send() is one sendto.
class UdpSender {
 public:
  UdpSender() = default;
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;
  ~UdpSender();
  /// Targets address:port; binds the sending socket to bind_address:bind_port first when given
  /// (so the receiver's source filter can be exercised).
  bool open(const std::string& address, std::uint16_t port, std::string& error, const std::string& bind_address = "",
            std::uint16_t bind_port = 0);
  /// Returns false when the kernel refused the datagram (buffer full, too large). No allocation.
  bool send(std::span<const std::uint8_t> payload);
  void close();

 private:
  linux::UniqueFd fd_;
  sockaddr_in dest_{};
};

/// Parses a dotted IPv4 address into network order. Returns false when it is not one.
bool parse_ipv4(const std::string& text, std::uint32_t& out_network_order);

}  // namespace saflip::drivers::net
