#pragma once
// What the kernel attaches to a received datagram or CAN frame when a socket asks for
// SO_TIMESTAMPNS and SO_RXQ_OVFL (the drivers in drivers/net and drivers/can/socketcan both do):
// the receive time (CLOCK_REALTIME) and the socket's cumulative overflow drop count.
//
// No allocation, no exceptions; O(control messages). Real-time thread.

#include <sys/socket.h>

#include <cstddef>
#include <cstdint>
#include <ctime>

namespace saflip::drivers::linux {

/// Control-buffer bytes per message for both, with room for the kernel's alignment.
inline constexpr std::size_t kReceiveControlBytes =
    CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t)) + 64;

struct ReceiveAncillary {
  bool has_stamp = false;
  timespec stamp_realtime{};  // SCM_TIMESTAMPNS: map with kernel_stamp_to_monotonic_ns (time.hpp)
  bool has_overflow = false;
  std::uint32_t overflow_total = 0;  // SO_RXQ_OVFL: cumulative for the socket, wraps at 2^32
};

/// Reads SCM_TIMESTAMPNS and SO_RXQ_OVFL out of a received message's control buffer; other
/// control messages are ignored.
[[nodiscard]] ReceiveAncillary read_receive_ancillary(msghdr& msg);

}  // namespace saflip::drivers::linux
