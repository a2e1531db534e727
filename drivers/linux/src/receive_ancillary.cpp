#include "saflip/linux/receive_ancillary.hpp"

#include <cstring>

namespace saflip::drivers::linux {

ReceiveAncillary read_receive_ancillary(msghdr& msg) {
  ReceiveAncillary a;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) {
      continue;
    }
    // memcpy: CMSG_DATA is not aligned for the payload's type.
    if (c->cmsg_type == SCM_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof(timespec))) {
      std::memcpy(&a.stamp_realtime, CMSG_DATA(c), sizeof(timespec));
      a.has_stamp = true;
    } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(std::uint32_t))) {
      std::memcpy(&a.overflow_total, CMSG_DATA(c), sizeof(std::uint32_t));
      a.has_overflow = true;
    }
  }
  return a;
}

}  // namespace saflip::drivers::linux
