#include "saflip/net/udp_receiver.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "saflip/linux/receive_ancillary.hpp"
#include "saflip/linux/time.hpp"

namespace saflip::drivers::net {
namespace {

constexpr std::size_t kControlBytes = linux::kReceiveControlBytes;

std::string sys_error(const std::string& what) {
  return what + ": " + std::strerror(errno);
}

}  // namespace

bool parse_ipv4(const std::string& text, std::uint32_t& out_network_order) {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) {
    return false;
  }
  out_network_order = a.s_addr;
  return true;
}

UdpReceiver::~UdpReceiver() {
  close();
}

void UdpReceiver::close() {
  fd_.reset();
}

bool UdpReceiver::open(const UdpConfig& cfg, std::string& error) {
  close();
  warnings_.clear();
  counters_ = {};
  cfg_ = cfg;
  if (cfg.batch == 0 || cfg.max_datagram_bytes == 0) {
    error = "udp: batch and max_datagram_bytes must be positive";
    return false;
  }
  std::uint32_t bind_ip = 0;
  if (!parse_ipv4(cfg.bind_address, bind_ip)) {
    error = "udp: bind_address '" + cfg.bind_address + "' is not an IPv4 address";
    return false;
  }
  source_ip_ = 0;
  if (!cfg.source_address.empty() && !parse_ipv4(cfg.source_address, source_ip_)) {
    error = "udp: source_address '" + cfg.source_address + "' is not an IPv4 address";
    return false;
  }
  std::uint32_t group = 0;
  std::uint32_t iface = 0;
  if (!cfg.multicast_group.empty()) {
    if (!parse_ipv4(cfg.multicast_group, group) || !IN_MULTICAST(ntohl(group))) {
      error = "udp: multicast_group '" + cfg.multicast_group + "' is not an IPv4 multicast address (224.0.0.0/4)";
      return false;
    }
    if (!parse_ipv4(cfg.multicast_interface, iface)) {
      error = "udp: multicast_interface '" + cfg.multicast_interface + "' is not an IPv4 address";
      return false;
    }
  }
  fd_.reset(::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!fd_) {
    error = sys_error("udp: socket");
    return false;
  }
  const int one = 1;
  // Several sensors (or a sensor and a recorder) may share a port.
  if (setsockopt(fd_.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0 ||
      setsockopt(fd_.get(), SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) != 0 ||
      setsockopt(fd_.get(), SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) != 0) {
    error = sys_error("udp: setsockopt (SO_REUSEADDR / SO_TIMESTAMPNS / SO_RXQ_OVFL)");
    close();
    return false;
  }
  // The kernel doubles the value it stores and caps the request at net.core.rmem_max.
  const int want = cfg.receive_buffer_bytes;
  setsockopt(fd_.get(), SOL_SOCKET, SO_RCVBUF, &want, sizeof want);
  socklen_t len = sizeof rcvbuf_bytes_;
  getsockopt(fd_.get(), SOL_SOCKET, SO_RCVBUF, &rcvbuf_bytes_, &len);
  if (rcvbuf_bytes_ < want && cfg.force_receive_buffer) {
    if (setsockopt(fd_.get(), SOL_SOCKET, SO_RCVBUFFORCE, &want, sizeof want) == 0) {
      getsockopt(fd_.get(), SOL_SOCKET, SO_RCVBUF, &rcvbuf_bytes_, &len);
    }
  }
  if (rcvbuf_bytes_ < want) {
    warnings_.push_back("udp port " + std::to_string(cfg.port) + ": receive buffer capped at " +
                        std::to_string(rcvbuf_bytes_) + " bytes (wanted " + std::to_string(want) +
                        "); raise sysctl net.core.rmem_max to at least " + std::to_string(want) +
                        " or packets will be lost under load");
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(cfg.port);
  addr.sin_addr.s_addr = bind_ip;
  if (::bind(fd_.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    error = sys_error("udp: bind " + cfg.bind_address + ":" + std::to_string(cfg.port));
    close();
    return false;
  }
  sockaddr_in bound{};
  socklen_t blen = sizeof bound;
  getsockname(fd_.get(), reinterpret_cast<sockaddr*>(&bound), &blen);
  local_port_ = ntohs(bound.sin_port);
  if (group != 0) {
    ip_mreq mreq{};
    mreq.imr_multiaddr.s_addr = group;
    mreq.imr_interface.s_addr = iface;
    if (setsockopt(fd_.get(), IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) != 0) {
      error = sys_error("udp: join multicast group " + cfg.multicast_group + " on " + cfg.multicast_interface);
      close();
      return false;
    }
  }
  const std::size_t n = cfg.batch;
  buffers_.assign(n * cfg.max_datagram_bytes, 0);
  controls_.assign(n * kControlBytes, 0);
  msgs_.assign(n, mmsghdr{});
  iovs_.assign(n, iovec{});
  addrs_.assign(n, sockaddr_in{});
  received_.assign(n, Received{});
  return true;
}

int UdpReceiver::receive() {
  if (!fd_) {
    return -1;
  }
  const std::size_t n = msgs_.size();
  for (std::size_t i = 0; i < n; ++i) {
    iovs_[i].iov_base = buffers_.data() + i * cfg_.max_datagram_bytes;
    iovs_[i].iov_len = cfg_.max_datagram_bytes;
    msghdr& h = msgs_[i].msg_hdr;
    h.msg_name = &addrs_[i];
    h.msg_namelen = sizeof(sockaddr_in);
    h.msg_iov = &iovs_[i];
    h.msg_iovlen = 1;
    h.msg_control = controls_.data() + i * kControlBytes;
    h.msg_controllen = kControlBytes;
    h.msg_flags = 0;
    msgs_[i].msg_len = 0;
  }
  ++counters_.calls;
  const int got = recvmmsg(fd_.get(), msgs_.data(), static_cast<unsigned>(n), MSG_DONTWAIT, nullptr);
  if (got < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
      return 0;
    }
    ++counters_.errors;
    return -1;
  }
  // Kernel timestamps are CLOCK_REALTIME: shift them by the current realtime-monotonic offset.
  const std::int64_t mono = linux::monotonic_ns();
  const std::int64_t offset = linux::realtime_minus_monotonic_ns();
  int accepted = 0;
  for (int i = 0; i < got; ++i) {
    const auto k = static_cast<std::size_t>(i);
    msghdr& h = msgs_[k].msg_hdr;
    const linux::ReceiveAncillary anc = linux::read_receive_ancillary(h);
    const std::int64_t t_ns = anc.has_stamp ? linux::kernel_stamp_to_monotonic_ns(anc.stamp_realtime, offset) : mono;
    if (anc.has_overflow) {
      counters_.kernel_dropped = anc.overflow_total;  // cumulative for the socket
    }
    if ((h.msg_flags & MSG_TRUNC) != 0) {
      ++counters_.truncated;
      continue;
    }
    if (source_ip_ != 0 && addrs_[k].sin_addr.s_addr != source_ip_) {
      ++counters_.wrong_source;
      continue;
    }
    if (!anc.has_stamp) {
      ++counters_.missing_timestamps;
    }
    Received& r = received_[static_cast<std::size_t>(accepted)];
    r.payload = {buffers_.data() + k * cfg_.max_datagram_bytes, msgs_[k].msg_len};
    r.t_ns = t_ns;
    r.src_ip = ntohl(addrs_[k].sin_addr.s_addr);
    r.src_port = ntohs(addrs_[k].sin_port);
    ++accepted;
    ++counters_.datagrams;
    counters_.bytes += msgs_[k].msg_len;
  }
  return accepted;
}

UdpSender::~UdpSender() {
  close();
}

void UdpSender::close() {
  fd_.reset();
}

bool UdpSender::open(const std::string& address, std::uint16_t port, std::string& error,
                     const std::string& bind_address, std::uint16_t bind_port) {
  close();
  std::uint32_t ip = 0;
  if (!parse_ipv4(address, ip)) {
    error = "udp sender: '" + address + "' is not an IPv4 address";
    return false;
  }
  fd_.reset(::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!fd_) {
    error = sys_error("udp sender: socket");
    return false;
  }
  if (!bind_address.empty()) {
    sockaddr_in local{};
    local.sin_family = AF_INET;
    local.sin_port = htons(bind_port);
    if (!parse_ipv4(bind_address, local.sin_addr.s_addr) ||
        ::bind(fd_.get(), reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
      error = sys_error("udp sender: bind " + bind_address);
      close();
      return false;
    }
  }
  if (IN_MULTICAST(ntohl(ip)) && !bind_address.empty()) {
    // Send the group's datagrams out of the bound interface, not the default route's.
    in_addr iface{};
    parse_ipv4(bind_address, iface.s_addr);
    if (setsockopt(fd_.get(), IPPROTO_IP, IP_MULTICAST_IF, &iface, sizeof iface) != 0) {
      error = sys_error("udp sender: IP_MULTICAST_IF " + bind_address);
      close();
      return false;
    }
  }
  dest_ = sockaddr_in{};
  dest_.sin_family = AF_INET;
  dest_.sin_port = htons(port);
  dest_.sin_addr.s_addr = ip;
  return true;
}

bool UdpSender::send(std::span<const std::uint8_t> payload) {
  if (!fd_) {
    return false;
  }
  const ssize_t n = ::sendto(fd_.get(), payload.data(), payload.size(), MSG_DONTWAIT,
                             reinterpret_cast<const sockaddr*>(&dest_), sizeof dest_);
  return n == static_cast<ssize_t>(payload.size());
}

}  // namespace saflip::drivers::net
