#pragma once
// A MAVLink peer on a loopback UDP socket for tests: plays the autopilot (or a stranger) against
// a UdpTransport, sending frames made with the codec and collecting what comes back.
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <vector>

#include "saflip/mavlink/frame.hpp"

namespace saflip::test::mavlink {

class UdpPeer {
 public:
  explicit UdpPeer(std::uint8_t sysid = 1, std::uint8_t compid = 1) : writer_(sysid, compid) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ok_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
  }
  UdpPeer(const UdpPeer&) = delete;
  UdpPeer& operator=(const UdpPeer&) = delete;
  ~UdpPeer() {
    if (fd_ >= 0) {
      ::close(fd_);
    }
  }
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] std::uint16_t port() const { return port_; }
  drivers::mavlink::FrameWriter& writer() { return writer_; }

  /// Sends raw bytes as one datagram to 127.0.0.1:to_port. No allocation.
  bool send_bytes(std::uint16_t to_port, const std::uint8_t* p, std::size_t n) const {
    sockaddr_in d{};
    d.sin_family = AF_INET;
    d.sin_port = htons(to_port);
    d.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return ::sendto(fd_, p, n, 0, reinterpret_cast<const sockaddr*>(&d), sizeof d) == static_cast<ssize_t>(n);
  }
  /// Sends one message as one frame. No allocation.
  template <typename M>
  bool send(std::uint16_t to_port, const M& m) {
    drivers::mavlink::FrameBuffer buf{};
    const std::size_t n = writer_.write(m, buf);
    return send_bytes(to_port, buf.data(), n);
  }

  /// Parses every datagram waiting (waiting up to wait_ms for the first) into frames, appended
  /// to `out`. Returns the number of frames added. Allocates only when `out` grows.
  std::size_t receive(std::vector<drivers::mavlink::Frame>& out, int wait_ms = 0) {
    std::size_t added = 0;
    pollfd p{fd_, POLLIN, 0};
    if (wait_ms > 0) {
      ::poll(&p, 1, wait_ms);
    }
    for (;;) {
      const ssize_t n = ::recv(fd_, rx_.data(), rx_.size(), MSG_DONTWAIT);
      if (n <= 0) {
        break;
      }
      std::span<const std::uint8_t> in(rx_.data(), static_cast<std::size_t>(n));
      drivers::mavlink::ParseEvent ev{};
      while ((ev = parser_.parse(in, frame_)) != drivers::mavlink::ParseEvent::kNeedMore) {
        if (ev == drivers::mavlink::ParseEvent::kFrame) {
          out.push_back(frame_);
          ++added;
        }
      }
      parser_.end_of_datagram();
    }
    return added;
  }
  /// Frames waiting are read and thrown away, without allocating.
  std::size_t discard() {
    std::size_t frames = 0;
    for (;;) {
      const ssize_t n = ::recv(fd_, rx_.data(), rx_.size(), MSG_DONTWAIT);
      if (n <= 0) {
        return frames;
      }
      std::span<const std::uint8_t> in(rx_.data(), static_cast<std::size_t>(n));
      drivers::mavlink::ParseEvent ev{};
      while ((ev = parser_.parse(in, frame_)) != drivers::mavlink::ParseEvent::kNeedMore) {
        frames += ev == drivers::mavlink::ParseEvent::kFrame ? 1U : 0U;
      }
      parser_.end_of_datagram();
    }
  }
  [[nodiscard]] const drivers::mavlink::Parser& parser() const { return parser_; }

 private:
  int fd_ = -1;
  bool ok_ = false;
  std::uint16_t port_ = 0;
  drivers::mavlink::FrameWriter writer_;
  drivers::mavlink::Parser parser_;
  drivers::mavlink::Frame frame_{};
  std::array<std::uint8_t, 4096> rx_{};
};

}  // namespace saflip::test::mavlink
