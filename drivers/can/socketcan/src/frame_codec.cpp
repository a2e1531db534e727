#include "saflip/socketcan/frame_codec.hpp"

#include <linux/can/error.h>

#include <algorithm>

namespace saflip::drivers::can {

bool from_kernel(const canfd_frame& in, std::size_t nbytes, hal::CanFrame& out) {
  if ((nbytes != CAN_MTU && nbytes != CANFD_MTU) || (in.can_id & CAN_ERR_FLAG) != 0) {
    return false;
  }
  const bool fd = nbytes == CANFD_MTU;
  if ((fd && (in.len > CANFD_MAX_DLEN || !hal::is_valid_fd_len(in.len))) || (!fd && in.len > CAN_MAX_DLEN)) {
    return false;
  }
  out.extended = (in.can_id & CAN_EFF_FLAG) != 0;
  out.id = in.can_id & (out.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  out.rtr = !fd && (in.can_id & CAN_RTR_FLAG) != 0;
  out.fd = fd;
  out.brs = fd && (in.flags & CANFD_BRS) != 0;
  out.len = in.len;
  std::copy_n(in.data, in.len, out.data.begin());
  return true;
}

std::size_t to_kernel(const hal::CanFrame& in, bool fd_allowed, canfd_frame& out) {
  const std::uint32_t max_id = in.extended ? CAN_EFF_MASK : CAN_SFF_MASK;
  if (in.id > max_id || (in.fd && (!fd_allowed || in.rtr || !hal::is_valid_fd_len(in.len))) ||
      (!in.fd && in.len > CAN_MAX_DLEN)) {
    return 0;
  }
  out = canfd_frame{};
  out.can_id = in.id | (in.extended ? CAN_EFF_FLAG : 0U) | (in.rtr ? CAN_RTR_FLAG : 0U);
  out.len = in.len;
  out.flags = in.fd && in.brs ? CANFD_BRS : 0;
  std::copy_n(in.data.begin(), in.len, out.data);
  return in.fd ? CANFD_MTU : CAN_MTU;
}

void apply_error_frame(const canfd_frame& err, hal::CanBusHealth& health) {
  ++health.error_frames;
  const canid_t cls = err.can_id & CAN_ERR_MASK;
  if ((cls & CAN_ERR_CRTL) != 0) {
    ++health.controller_problems;
    const std::uint8_t crtl = err.data[1];
    if ((crtl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0) {
      health.state = hal::CanBusState::kPassive;
    } else if ((crtl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0) {
      health.state = hal::CanBusState::kWarning;
    } else if ((crtl & CAN_ERR_CRTL_ACTIVE) != 0) {
      health.state = hal::CanBusState::kActive;
    }
  }
  if ((cls & CAN_ERR_BUSOFF) != 0) {
    ++health.bus_off_events;
    health.state = hal::CanBusState::kBusOff;
  }
  if ((cls & CAN_ERR_RESTARTED) != 0) {
    ++health.restarted_events;
    health.state = hal::CanBusState::kActive;
  }
}

}  // namespace saflip::drivers::can
