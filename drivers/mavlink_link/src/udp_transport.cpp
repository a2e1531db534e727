#include "saflip/mavlink_link/udp_transport.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

namespace saflip::drivers::mavlink_link {

bool UdpTransport::open(const UdpTransportConfig& cfg, std::string& error) {
  counters_ = {};
  net::UdpConfig rc;
  rc.bind_address = cfg.bind_address;
  rc.port = cfg.local_port;
  rc.batch = cfg.batch;
  // A MAVLink frame is at most 280 bytes; a datagram holds a few of them. Larger datagrams are
  // not MAVLink and are counted as truncated by the receiver.
  rc.max_datagram_bytes = 2048;
  rc.receive_buffer_bytes = 1024 * 1024;
  rc.force_receive_buffer = false;
  peer_ip_ = 0;
  peer_port_ = 0;
  configured_ = false;
  if (!cfg.peer_address.empty()) {
    std::uint32_t ip = 0;
    if (!net::parse_ipv4(cfg.peer_address, ip) || ip == 0) {
      error = "mavlink udp: peer_address '" + cfg.peer_address + "' is not a unicast IPv4 address";
      return false;
    }
    if (cfg.peer_port == 0) {
      error = "mavlink udp: peer_port must be 1..65535 when peer_address is given";
      return false;
    }
    peer_ip_ = ntohl(ip);
    peer_port_ = cfg.peer_port;
    configured_ = true;
  }
  if (!rx_.open(rc, error)) {
    error = "mavlink " + error;
    return false;
  }
  chunks_.assign(cfg.batch, RxChunk{});
  return true;
}

int UdpTransport::receive() {
  const int n = rx_.receive();
  const net::UdpCounters& rc = rx_.counters();
  counters_.kernel_dropped = rc.kernel_dropped;
  counters_.rx_errors = rc.errors;
  if (n <= 0) {
    return n;
  }
  int accepted = 0;
  for (int i = 0; i < n; ++i) {
    const hal::Datagram d = rx_.datagram(static_cast<std::size_t>(i));
    if (peer_ip_ != 0 && (d.src_ip != peer_ip_ || d.src_port != peer_port_)) {
      ++counters_.foreign_source;
      continue;
    }
    chunks_[static_cast<std::size_t>(accepted++)] = RxChunk{d.payload, d.t_ns, true, d.src_ip, d.src_port};
    ++counters_.chunks;
    counters_.rx_bytes += d.payload.size();
  }
  return accepted;
}

bool UdpTransport::learn_peer(const RxChunk& from) {
  if (configured_ || peer_ip_ != 0 || from.src_ip == 0) {
    return false;
  }
  peer_ip_ = from.src_ip;
  peer_port_ = from.src_port;
  return true;
}

bool UdpTransport::send(std::span<const std::uint8_t> frame) {
  if (peer_ip_ == 0) {
    ++counters_.tx_no_peer;
    return false;
  }
  sockaddr_in dest{};
  dest.sin_family = AF_INET;
  dest.sin_port = htons(peer_port_);
  dest.sin_addr.s_addr = htonl(peer_ip_);
  const ssize_t n = ::sendto(rx_.fd(), frame.data(), frame.size(), MSG_DONTWAIT,
                             reinterpret_cast<const sockaddr*>(&dest), sizeof dest);
  if (n != static_cast<ssize_t>(frame.size())) {
    ++counters_.tx_failed;
    return false;
  }
  ++counters_.tx_frames;
  counters_.tx_bytes += frame.size();
  return true;
}

}  // namespace saflip::drivers::mavlink_link
