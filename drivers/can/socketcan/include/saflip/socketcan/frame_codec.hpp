#pragma once
// Conversions between SocketCAN's kernel structures and hal types, and the interpretation of
// error frames (linux/can/error.h) as bus health. Pure: no I/O, no allocation, O(1), any thread.

#include <linux/can.h>

#include <cstddef>

#include "saflip/hal/can.hpp"

namespace saflip::drivers::can {

/// A frame read from a raw socket (`nbytes` = CAN_MTU or CANFD_MTU) -> hal frame. False for any
/// other size, an error frame or an invalid length (the caller counts it).
[[nodiscard]] bool from_kernel(const canfd_frame& in, std::size_t nbytes, hal::CanFrame& out);

/// hal frame -> kernel frame to write; returns the number of bytes to write (CAN_MTU or
/// CANFD_MTU), 0 when the frame is invalid (id too large, length not encodable, FD without
/// `fd_allowed`, RTR with FD).
[[nodiscard]] std::size_t to_kernel(const hal::CanFrame& in, bool fd_allowed, canfd_frame& out);

/// Applies one error frame (can_id has CAN_ERR_FLAG) to the health counters and state.
void apply_error_frame(const canfd_frame& err, hal::CanBusHealth& health);

}  // namespace saflip::drivers::can
