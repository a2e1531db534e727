#include "saflip/socketcan/socketcan.hpp"

#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "saflip/linux/receive_ancillary.hpp"
#include "saflip/linux/time.hpp"
#include "saflip/socketcan/frame_codec.hpp"

namespace saflip::drivers::can {

const char* open_result_name(OpenResult r) {
  switch (r) {
    case OpenResult::kOk:
      return "ok";
    case OpenResult::kBadName:
      return "bad interface name";
    case OpenResult::kNoSuchInterface:
      return "no such CAN interface";
    case OpenResult::kNoCanSupport:
      return "kernel has no CAN support";
    case OpenResult::kSocketError:
      return "socket error";
  }
  return "unknown";
}

SocketCan::~SocketCan() {
  close_socket();
}

void SocketCan::close_socket() {
  fd_.reset();
  fd_enabled_ = false;
}

OpenResult SocketCan::open(std::string_view iface) {
  close_socket();
  if (iface.empty() || iface.size() >= name_.size() || iface.find('/') != std::string_view::npos) {
    return OpenResult::kBadName;
  }
  name_.fill('\0');
  std::copy(iface.begin(), iface.end(), name_.begin());
  const OpenResult r = open_socket();
  health_.state = r == OpenResult::kOk ? hal::CanBusState::kActive : hal::CanBusState::kDown;
  return r;
}

OpenResult SocketCan::open_socket() {
  linux::UniqueFd sock(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
  if (!sock) {
    last_errno_ = errno;
    return errno == EAFNOSUPPORT || errno == EPROTONOSUPPORT ? OpenResult::kNoCanSupport : OpenResult::kSocketError;
  }
  const int s = sock.get();
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, name_.data(), name_.size());
  if (::ioctl(s, SIOCGIFINDEX, &ifr) < 0) {
    last_errno_ = errno;
    return OpenResult::kNoSuchInterface;
  }
  const int index = ifr.ifr_ifindex;
  // FD only when the device can carry it (MTU 72) and the kernel accepts the option.
  bool fd = false;
  if (cfg_.want_fd && ::ioctl(s, SIOCGIFMTU, &ifr) == 0 && ifr.ifr_mtu == static_cast<int>(CANFD_MTU)) {
    const int on = 1;
    fd = ::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) == 0;
  }
  if (cfg_.n_filters > 0) {
    std::array<can_filter, SocketCanConfig::kMaxFilters> f{};
    const std::size_t n = std::min(cfg_.n_filters, f.size());
    for (std::size_t i = 0; i < n; ++i) {
      const CanFilter& c = cfg_.filters[i];
      const canid_t kind = c.extended ? CAN_EFF_FLAG : 0U;
      f[i].can_id = (c.id & (c.extended ? CAN_EFF_MASK : CAN_SFF_MASK)) | kind;
      f[i].can_mask = (c.mask & (c.extended ? CAN_EFF_MASK : CAN_SFF_MASK)) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    (void)::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, f.data(), static_cast<socklen_t>(n * sizeof(can_filter)));
  }
  if (cfg_.error_frames) {
    const can_err_mask_t mask = CAN_ERR_MASK & ~CAN_ERR_BUSERROR;  // bus errors "may flood"
    (void)::setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &mask, sizeof(mask));
  }
  if (cfg_.receive_own) {
    const int on = 1;
    (void)::setsockopt(s, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof(on));
  }
  const int on = 1;
  (void)::setsockopt(s, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on));
  (void)::setsockopt(s, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on));
  // A large receive buffer rides out scheduling gaps; FORCE needs CAP_NET_ADMIN, so fall back.
  if (::setsockopt(s, SOL_SOCKET, SO_RCVBUFFORCE, &cfg_.rcvbuf_bytes, sizeof(cfg_.rcvbuf_bytes)) < 0) {
    (void)::setsockopt(s, SOL_SOCKET, SO_RCVBUF, &cfg_.rcvbuf_bytes, sizeof(cfg_.rcvbuf_bytes));
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = index;
  if (::bind(s, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) < 0) {
    last_errno_ = errno;
    return last_errno_ == ENODEV ? OpenResult::kNoSuchInterface : OpenResult::kSocketError;
  }
  fd_ = std::move(sock);
  ifindex_ = index;
  fd_enabled_ = fd;
  last_ovfl_ = 0;
  need_reopen_ = false;
  for (std::size_t i = 0; i < kBatch; ++i) {
    rx_iov_[i] = iovec{&rx_frames_[i], sizeof(canfd_frame)};
  }
  return OpenResult::kOk;
}

void SocketCan::on_down(int err) {
  last_errno_ = err;
  health_.state = hal::CanBusState::kDown;
  // ENODEV/ENXIO: the interface was unregistered and the socket unbound; it must be reopened.
  if (err == ENODEV || err == ENXIO) {
    need_reopen_ = true;
  }
}

void SocketCan::maybe_recover() {
  const std::int64_t now = linux::monotonic_ns();
  if (now < next_recover_ns_) {
    return;
  }
  next_recover_ns_ = now + cfg_.reopen_interval_ns;
  if (fd_ && !need_reopen_) {
    ifreq ifr{};
    std::memcpy(ifr.ifr_name, name_.data(), name_.size());
    if (::ioctl(fd_.get(), SIOCGIFINDEX, &ifr) < 0 || ifr.ifr_ifindex != ifindex_) {
      need_reopen_ = true;  // gone, or replaced by a new interface of the same name
    } else if (::ioctl(fd_.get(), SIOCGIFFLAGS, &ifr) == 0 && (ifr.ifr_flags & IFF_UP) != 0) {
      health_.state = hal::CanBusState::kActive;
      return;
    } else {
      return;
    }
  }
  const std::uint64_t reopens = health_.reopen_count;
  close_socket();
  if (open_socket() == OpenResult::kOk) {
    health_.reopen_count = reopens + 1;
    health_.state = hal::CanBusState::kActive;
  }
}

int SocketCan::send(const hal::CanFrame& frame) {
  if (health_.state == hal::CanBusState::kDown || !fd_) {
    maybe_recover();
    if (health_.state == hal::CanBusState::kDown || !fd_) {
      return -1;
    }
  }
  canfd_frame kf{};
  const std::size_t n = to_kernel(frame, fd_enabled_, kf);
  if (n == 0) {
    ++health_.tx_errors;
    return -1;
  }
  for (int attempt = 0;; ++attempt) {
    const ssize_t w = ::send(fd_.get(), &kf, n, MSG_DONTWAIT);
    if (w == static_cast<ssize_t>(n)) {
      ++health_.tx_frames;
      return 1;
    }
    const int err = w < 0 ? errno : EIO;
    if (err == ENOBUFS || err == EAGAIN) {
      // The queue is full: wait a bounded time for room rather than spin or fail outright.
      if (attempt >= cfg_.send_retries) {
        ++health_.tx_would_block;
        return 0;
      }
      ++health_.tx_enobufs_retries;
      pollfd p{fd_.get(), POLLOUT, 0};
      const timespec wait = linux::to_timespec(cfg_.send_retry_wait_ns);
      (void)::ppoll(&p, 1, &wait, nullptr);
      continue;
    }
    if (err == EINTR) {
      continue;
    }
    ++health_.tx_errors;
    if (err == ENETDOWN || err == ENODEV || err == ENXIO) {
      on_down(err);
    }
    last_errno_ = err;
    return -1;
  }
}

void SocketCan::handle_cmsgs(msghdr& msg, std::int64_t realtime_to_mono_ns, std::int64_t now_mono_ns,
                             std::int64_t& t_ns) {
  const linux::ReceiveAncillary anc = linux::read_receive_ancillary(msg);
  t_ns = anc.has_stamp ? linux::kernel_stamp_to_monotonic_ns(anc.stamp_realtime, realtime_to_mono_ns) : now_mono_ns;
  if (anc.has_overflow) {
    health_.rx_kernel_dropped += static_cast<std::uint32_t>(anc.overflow_total - last_ovfl_);  // wraps at 2^32
    last_ovfl_ = anc.overflow_total;
  }
}

int SocketCan::receive(std::span<hal::CanFrame> out) {
  if (health_.state == hal::CanBusState::kDown || !fd_) {
    maybe_recover();
    if (health_.state == hal::CanBusState::kDown || !fd_) {
      return -1;
    }
  }
  int delivered = 0;
  while (static_cast<std::size_t>(delivered) < out.size()) {
    const std::size_t want = std::min(kBatch, out.size() - static_cast<std::size_t>(delivered));
    for (std::size_t i = 0; i < want; ++i) {
      rx_msgs_[i] = mmsghdr{};
      rx_msgs_[i].msg_hdr.msg_iov = &rx_iov_[i];
      rx_msgs_[i].msg_hdr.msg_iovlen = 1;
      rx_msgs_[i].msg_hdr.msg_control = rx_cmsg_[i].data();
      rx_msgs_[i].msg_hdr.msg_controllen = rx_cmsg_[i].size();
    }
    const int n = ::recvmmsg(fd_.get(), rx_msgs_.data(), static_cast<unsigned>(want), MSG_DONTWAIT, nullptr);
    if (n < 0) {
      const int err = errno;
      if (err == EAGAIN || err == EINTR) {
        break;
      }
      on_down(err);
      return delivered > 0 ? delivered : -1;
    }
    // One clock pair per batch maps the kernel's CLOCK_REALTIME stamps to CLOCK_MONOTONIC.
    const std::int64_t mono = linux::monotonic_ns();
    const std::int64_t offset = linux::realtime_minus_monotonic_ns();
    for (int i = 0; i < n; ++i) {
      mmsghdr& m = rx_msgs_[static_cast<std::size_t>(i)];
      std::int64_t t_ns = 0;
      handle_cmsgs(m.msg_hdr, offset, mono, t_ns);
      const canfd_frame& kf = rx_frames_[static_cast<std::size_t>(i)];
      if (m.msg_len == CAN_MTU && (kf.can_id & CAN_ERR_FLAG) != 0) {
        apply_error_frame(kf, health_);
        continue;
      }
      hal::CanFrame& f = out[static_cast<std::size_t>(delivered)];
      if (!from_kernel(kf, m.msg_len, f)) {
        ++health_.rx_malformed;
        continue;
      }
      f.t_ns = t_ns;
      ++health_.rx_frames;
      ++delivered;
    }
    if (static_cast<std::size_t>(n) < want) {
      break;
    }
  }
  return delivered;
}

}  // namespace saflip::drivers::can
