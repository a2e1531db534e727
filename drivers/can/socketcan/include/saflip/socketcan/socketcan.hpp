#pragma once
// hal::CanBus on a Linux raw CAN socket bound to one named interface (can0, vcan0, ...).
//
// - non-blocking and batched: receive() drains up to 32 frames per recvmmsg call;
// - CAN FD when the interface's MTU allows it (classic otherwise);
// - filters and error frames (bus-off, controller problems, restarted) as health;
// - kernel receive timestamps (SO_TIMESTAMPNS, CLOCK_REALTIME) mapped to CLOCK_MONOTONIC;
// - the kernel's drop counter (SO_RXQ_OVFL) accumulated into health().rx_kernel_dropped;
// - ENOBUFS on send: up to `send_retries` waits of `send_retry_wait_ns` for POLLOUT, then the
//   frame is refused (returns 0) and counted; never a spin;
// - when the interface goes down or disappears, calls fail with < 0 and the driver re-checks the
//   interface (at most every `reopen_interval_ns`), reopening the socket when it comes back.
//
// open() runs at initialisation. send(), receive() and health() never allocate; they make only
// non-blocking system calls (plus the bounded ENOBUFS wait). One thread at a time.

#include <linux/can.h>
#include <net/if.h>
#include <sys/socket.h>

#include <array>
#include <cstdint>
#include <ctime>
#include <span>
#include <string_view>

#include "saflip/hal/can.hpp"
#include "saflip/linux/receive_ancillary.hpp"
#include "saflip/linux/unique_fd.hpp"

namespace saflip::drivers::can {

/// Accept frames whose identifier matches `id` under `mask` (kernel semantics:
/// received_id & mask == id & mask), of the given kind.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = true;
};

struct SocketCanConfig {
  static constexpr std::size_t kMaxFilters = 16;
  std::array<CanFilter, kMaxFilters> filters{};
  std::size_t n_filters = 0;  // 0: accept everything
  bool want_fd = true;        // use FD when the interface supports it
  bool error_frames = true;   // subscribe to error frames (all classes but bus-error floods)
  bool receive_own = false;   // also receive what this socket sent (CAN_RAW_RECV_OWN_MSGS)
  int rcvbuf_bytes = 1 << 20;
  int send_retries = 3;
  std::int64_t send_retry_wait_ns = 1'000'000;
  std::int64_t reopen_interval_ns = 100'000'000;
};

enum class OpenResult : std::uint8_t { kOk, kBadName, kNoSuchInterface, kNoCanSupport, kSocketError };
[[nodiscard]] const char* open_result_name(OpenResult r);

class SocketCan final : public hal::CanBus {
 public:
  static constexpr std::size_t kBatch = 32;

  explicit SocketCan(const SocketCanConfig& cfg = {}) : cfg_(cfg) {}
  ~SocketCan() override;
  SocketCan(const SocketCan&) = delete;
  SocketCan& operator=(const SocketCan&) = delete;

  /// Opens and binds the socket on `iface`. Initialisation only (not real-time). On kOk the bus
  /// is up; otherwise nothing is open and `last_errno()` tells why.
  OpenResult open(std::string_view iface);

  int send(const hal::CanFrame& frame) override;
  int receive(std::span<hal::CanFrame> out) override;
  [[nodiscard]] bool fd_enabled() const override { return fd_enabled_; }
  [[nodiscard]] hal::CanBusHealth health() const override { return health_; }

  /// The socket, for poll()/select() by non-real-time callers; -1 while closed.
  [[nodiscard]] int fd() const { return fd_.get(); }
  [[nodiscard]] int last_errno() const { return last_errno_; }

 private:
  OpenResult open_socket();
  void close_socket();
  void on_down(int err);
  void maybe_recover();
  void handle_cmsgs(msghdr& msg, std::int64_t realtime_to_mono_ns, std::int64_t now_mono_ns, std::int64_t& t_ns);

  SocketCanConfig cfg_;
  std::array<char, IFNAMSIZ> name_{};
  linux::UniqueFd fd_;
  int ifindex_ = 0;
  bool fd_enabled_ = false;
  bool need_reopen_ = false;
  std::int64_t next_recover_ns_ = 0;
  int last_errno_ = 0;
  std::uint32_t last_ovfl_ = 0;
  hal::CanBusHealth health_{};

  // recvmmsg state, preallocated.
  static constexpr std::size_t kCmsgBytes = linux::kReceiveControlBytes;
  std::array<canfd_frame, kBatch> rx_frames_{};
  std::array<iovec, kBatch> rx_iov_{};
  std::array<mmsghdr, kBatch> rx_msgs_{};
  std::array<std::array<std::uint8_t, kCmsgBytes>, kBatch> rx_cmsg_{};
};

}  // namespace saflip::drivers::can
