#include "saflip/systemd/notifier.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace saflip::drivers::systemd {

namespace {

// Decimal digits only, the whole string, > 0.
bool parse_positive(const char* text, std::uint64_t& value) {
  if (text == nullptr || *text == '\0') {
    return false;
  }
  const char* end = text + std::strlen(text);
  std::uint64_t v = 0;
  const auto [ptr, ec] = std::from_chars(text, end, v);
  if (ec != std::errc{} || ptr != end || v == 0) {
    return false;
  }
  value = v;
  return true;
}

}  // namespace

std::uint64_t parse_watchdog_usec(const char* usec, const char* pid, long self_pid) {
  std::uint64_t interval_us = 0;
  if (!parse_positive(usec, interval_us)) {
    return 0;
  }
  if (pid != nullptr) {
    // WATCHDOG_PID says which process the watchdog is meant for; a child that inherited the
    // environment must not feed it.
    std::uint64_t for_pid = 0;
    if (!parse_positive(pid, for_pid) || self_pid <= 0 || for_pid != static_cast<std::uint64_t>(self_pid)) {
      return 0;
    }
  }
  return interval_us;
}

Notifier::Notifier(Notifier&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      address_(other.address_),
      address_length_(other.address_length_),
      watchdog_us_(other.watchdog_us_),
      counters_(other.counters_) {}

Notifier& Notifier::operator=(Notifier&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    address_ = other.address_;
    address_length_ = other.address_length_;
    watchdog_us_ = other.watchdog_us_;
    counters_ = other.counters_;
  }
  return *this;
}

Notifier::~Notifier() {
  close();
}

void Notifier::close() {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

bool Notifier::open_from_environment(std::string& error) {
  close();
  watchdog_us_ =
      parse_watchdog_usec(std::getenv("WATCHDOG_USEC"), std::getenv("WATCHDOG_PID"), static_cast<long>(::getpid()));
  const char* socket_name = std::getenv("NOTIFY_SOCKET");
  if (socket_name == nullptr || *socket_name == '\0') {
    return true;  // not started by systemd (or by a unit without Type=notify)
  }
  if (!open(socket_name, error)) {
    error = "NOTIFY_SOCKET: " + error;
    return false;
  }
  return true;
}

bool Notifier::open(std::string_view address, std::string& error) {
  close();
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::size_t capacity = sizeof(addr.sun_path);
  std::size_t path_bytes = 0;
  if (!address.empty() && address.front() == '@') {
    // Abstract namespace: a leading NUL, then the name; the length, not a terminator, ends it.
    const std::string_view name = address.substr(1);
    if (name.empty() || name.size() + 1 > capacity) {
      error = "'" + std::string(address) + "': expected @name of 1 to " + std::to_string(capacity - 1) + " bytes";
      return false;
    }
    addr.sun_path[0] = '\0';
    std::memcpy(&addr.sun_path[1], name.data(), name.size());
    path_bytes = name.size() + 1;
  } else if (!address.empty() && address.front() == '/') {
    if (address.size() + 1 > capacity) {
      error =
          "'" + std::string(address) + "': expected a socket path shorter than " + std::to_string(capacity) + " bytes";
      return false;
    }
    std::memcpy(&addr.sun_path[0], address.data(), address.size());
    path_bytes = address.size() + 1;  // with its terminating NUL
  } else {
    error = "'" + std::string(address) + "': expected an absolute socket path or @name";
    return false;
  }
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) {
    error = std::string("socket(AF_UNIX, SOCK_DGRAM): ") + std::strerror(errno);
    return false;
  }
  fd_ = fd;
  address_ = addr;
  address_length_ = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + path_bytes);
  return true;
}

bool Notifier::notify(std::string_view state) {
  if (fd_ < 0) {
    return false;
  }
  // Non-blocking, and no SIGPIPE: a busy or vanished systemd costs one failed send, never a stall.
  const ssize_t n = ::sendto(fd_, state.data(), state.size(), MSG_NOSIGNAL | MSG_DONTWAIT,
                             reinterpret_cast<const sockaddr*>(&address_), address_length_);
  if (n < 0 || static_cast<std::size_t>(n) != state.size()) {
    ++counters_.failed;
    counters_.last_errno = n < 0 ? errno : EMSGSIZE;
    return false;
  }
  ++counters_.sent;
  return true;
}

bool Notifier::status(std::string_view text) {
  constexpr std::string_view kKey = "STATUS=";
  std::array<char, kKey.size() + kMaxStatusBytes> message{};
  if (text.size() > kMaxStatusBytes) {
    text = text.substr(0, kMaxStatusBytes);
    ++counters_.truncated;
  }
  std::memcpy(message.data(), kKey.data(), kKey.size());
  if (!text.empty()) {
    std::memcpy(message.data() + kKey.size(), text.data(), text.size());
  }
  return notify(std::string_view(message.data(), kKey.size() + text.size()));
}

}  // namespace saflip::drivers::systemd
