#pragma once
// systemd's service notification protocol (sd_notify(3)) without libsystemd: "KEY=VALUE" lines in
// one datagram to the AF_UNIX socket named by $NOTIFY_SOCKET (a path, or "@name" for an abstract
// socket). With `Type=notify` the unit waits for READY=1 before it counts as started; with
// `WatchdogSec=` systemd restarts the service when WATCHDOG=1 stops arriving.
//
// open*() run at start-up: they read the environment, create the socket and may allocate (the
// error text). notify() and its shorthands are the real-time path: one non-blocking sendto() of
// caller or stack memory, no allocation, O(length). A Notifier is used by one thread at a time.
// Not under systemd (no NOTIFY_SOCKET), a Notifier is disabled and every notification is a
// no-op, so the same binary runs from a shell.

#include <sys/socket.h>
#include <sys/un.h>

#include <cstdint>
#include <string>
#include <string_view>

namespace saflip::drivers::systemd {

struct NotifyCounters {
  std::uint64_t sent = 0;
  std::uint64_t failed = 0;     // sendto failed (systemd gone, socket full): the errno is in last_errno
  std::uint64_t truncated = 0;  // status() texts cut to kMaxStatusBytes
  int last_errno = 0;
};

class Notifier {
 public:
  /// Longest STATUS= text status() sends; longer texts are cut (and counted).
  static constexpr std::size_t kMaxStatusBytes = 200;

  Notifier() = default;  // disabled
  Notifier(const Notifier&) = delete;
  Notifier& operator=(const Notifier&) = delete;
  Notifier(Notifier&& other) noexcept;
  Notifier& operator=(Notifier&& other) noexcept;
  ~Notifier();

  /// Start-up. Reads NOTIFY_SOCKET, WATCHDOG_USEC and WATCHDOG_PID. Unset NOTIFY_SOCKET: returns
  /// true, disabled. Set but unusable (too long, unsupported kind, socket() failed): returns false
  /// with `error` naming the variable and what was expected; the Notifier stays disabled.
  bool open_from_environment(std::string& error);

  /// Start-up: sends to `address` (a filesystem path, or "@name" for an abstract socket). Returns
  /// false with `error` when the address cannot be used.
  bool open(std::string_view address, std::string& error);

  [[nodiscard]] bool enabled() const { return fd_ >= 0; }

  /// Sends `state` (one or more "KEY=VALUE" lines) as one datagram. Returns true when it was sent;
  /// false when disabled (not counted) or the send failed (counted). Never blocks or allocates.
  bool notify(std::string_view state);
  bool ready() { return notify("READY=1"); }
  bool watchdog() { return notify("WATCHDOG=1"); }
  bool stopping() { return notify("STOPPING=1"); }
  /// "STATUS=<text>", shown by `systemctl status`. Built on the stack; no allocation.
  bool status(std::string_view text);

  /// The watchdog period systemd asked for (WATCHDOG_USEC, for this process per WATCHDOG_PID), in
  /// microseconds; 0 when there is none. Send WATCHDOG=1 at least twice per period.
  [[nodiscard]] std::uint64_t watchdog_interval_us() const { return watchdog_us_; }

  [[nodiscard]] const NotifyCounters& counters() const { return counters_; }

 private:
  void close();

  int fd_ = -1;
  sockaddr_un address_{};
  socklen_t address_length_ = 0;
  std::uint64_t watchdog_us_ = 0;
  NotifyCounters counters_{};
};

/// The watchdog period from the values of WATCHDOG_USEC and WATCHDOG_PID (either may be null):
/// 0 when usec is absent, not a positive decimal, or pid names another process than `self_pid`.
/// Pure; no allocation.
[[nodiscard]] std::uint64_t parse_watchdog_usec(const char* usec, const char* pid, long self_pid);

}  // namespace saflip::drivers::systemd
