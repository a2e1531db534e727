#pragma once
// CAN bus interface between drivers and the rest of saflip (DESIGN 2, 5). Plain frame type plus an
// abstract, non-blocking bus in the ArduPilot AP_HAL::CANIface style: every call returns < 0 on
// error, 0 when it would block (nothing received / no space to send), > 0 on success.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace saflip::hal {

/// One classic or FD frame. `id` holds the bare 11- or 29-bit identifier; the kind is in flags so
/// that no code has to know SocketCAN's flag bits.
struct CanFrame {
  static constexpr std::size_t kMaxClassicLen = 8;
  static constexpr std::size_t kMaxFdLen = 64;

  std::uint32_t id = 0;
  bool extended = false;  // 29-bit identifier
  bool fd = false;        // CAN FD frame (len may be up to 64)
  bool brs = false;       // FD bit-rate switch
  bool rtr = false;       // classic remote request (no data)
  std::uint8_t len = 0;   // data bytes; for FD one of 0..8, 12, 16, 20, 24, 32, 48, 64
  std::array<std::uint8_t, kMaxFdLen> data{};
  std::int64_t t_ns = 0;  // receive time, CLOCK_MONOTONIC ns (kernel stamp); ignored on send

  [[nodiscard]] std::span<const std::uint8_t> payload() const { return {data.data(), len}; }
};

/// True when `len` is a length an FD frame can carry (0..8, 12, 16, 20, 24, 32, 48, 64). O(1).
[[nodiscard]] constexpr bool is_valid_fd_len(std::size_t len) {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 || len == 64;
}

/// Controller state as the error frames report it; vcan stays kActive forever.
enum class CanBusState : std::uint8_t { kActive, kWarning, kPassive, kBusOff, kDown };

/// Health of one bus: the state plus cumulative counters of everything that went wrong. Counters
/// only grow; readers take deltas.
struct CanBusHealth {
  CanBusState state = CanBusState::kDown;
  std::uint64_t rx_frames = 0;
  std::uint64_t tx_frames = 0;
  std::uint64_t rx_kernel_dropped = 0;   // SO_RXQ_OVFL: frames the kernel dropped for us
  std::uint64_t rx_malformed = 0;        // reads of an unexpected size
  std::uint64_t tx_would_block = 0;      // send found no space (ENOBUFS/EAGAIN after retries)
  std::uint64_t tx_enobufs_retries = 0;  // bounded retries after ENOBUFS
  std::uint64_t tx_errors = 0;           // any other send failure
  std::uint64_t error_frames = 0;        // all error frames received
  std::uint64_t bus_off_events = 0;
  std::uint64_t controller_problems = 0;  // CAN_ERR_CRTL: overflow, warning, passive
  std::uint64_t restarted_events = 0;
  std::uint64_t reopen_count = 0;  // successful reopen after the interface went away
};

class CanBus {
 public:
  virtual ~CanBus() = default;

  /// Queues one frame. Returns 1 when sent, 0 when there is no space (retry later), < 0 on error
  /// (frame invalid for this bus, bus down). Never blocks or allocates; real-time thread.
  virtual int send(const CanFrame& frame) = 0;

  /// Reads up to out.size() data frames received since the last call (error frames go to
  /// health()). Returns the number read (> 0), 0 when none are waiting, < 0 when the bus is down.
  /// Never blocks or allocates; O(out.size()); real-time thread.
  virtual int receive(std::span<CanFrame> out) = 0;

  /// Whether FD frames can be sent and received. O(1), no allocation, any thread owning the bus.
  [[nodiscard]] virtual bool fd_enabled() const = 0;

  /// Current state and counters. O(1), no allocation; same thread as send/receive.
  [[nodiscard]] virtual CanBusHealth health() const = 0;
};

}  // namespace saflip::hal
