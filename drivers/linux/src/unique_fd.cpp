#include "saflip/linux/unique_fd.hpp"

#include <unistd.h>

namespace saflip::drivers::linux {

void UniqueFd::reset(int fd) {
  if (fd_ >= 0 && fd_ != fd) {
    // Not retried on EINTR: on Linux the descriptor is released even then, and a retry could
    // close a descriptor another thread has just been given.
    ::close(fd_);
  }
  fd_ = fd;
}

}  // namespace saflip::drivers::linux
