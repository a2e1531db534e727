// saflip-fw's SystemdWatchdogTask on the real Executive, with a clock this test drives and a real
// notification socket: a loop that keeps its period feeds systemd's watchdog every half period; a
// starved loop (skipping most periods) stops feeding it, so systemd would restart the service.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "saflip/hal/clock.hpp"
#include "saflip/rt/executive.hpp"
#include "saflip/systemd/notifier.hpp"
#include "systemd_watchdog.hpp"

namespace {

constexpr std::int64_t kPeriodNs = 20'000'000;  // 50 Hz

// Time moves only when the executive sleeps, or when a cycle "takes" time (stall_ns).
class DrivenClock final : public saflip::hal::Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() const override { return now_ns_; }
  void sleep_until_ns(std::int64_t t_ns) override { now_ns_ = t_ns > now_ns_ ? t_ns : now_ns_; }
  void advance(std::int64_t dt_ns) { now_ns_ += dt_ns; }

 private:
  std::int64_t now_ns_ = 1'000'000'000;
};

// systemd's side: an abstract datagram socket.
class SystemdSocket {
 public:
  SystemdSocket() : name_("@saflip-test-watchdog-" + std::to_string(::getpid())) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::memcpy(&addr.sun_path[1], name_.data() + 1, name_.size() - 1);
    EXPECT_EQ(::bind(fd_, reinterpret_cast<const sockaddr*>(&addr),
                     static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name_.size())),
              0);
  }
  SystemdSocket(const SystemdSocket&) = delete;
  SystemdSocket& operator=(const SystemdSocket&) = delete;
  ~SystemdSocket() { ::close(fd_); }
  [[nodiscard]] const std::string& name() const { return name_; }
  // WATCHDOG=1 datagrams queued since the last call (stack buffer: no allocation).
  int take_watchdogs() {
    std::array<char, 256> buf{};
    int n = 0;
    for (;;) {
      const ssize_t got = ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT);
      if (got < 0) {
        return n;
      }
      if (std::string_view(buf.data(), static_cast<std::size_t>(got)) == "WATCHDOG=1") {
        ++n;
      }
    }
  }

 private:
  std::string name_;
  int fd_ = -1;
};

// The flight application's stand-in: counts cycles, drains systemd's socket, and from
// `starve_after` on takes five periods per cycle (the executive then skips them).
class Task final : public saflip::rt::CycleTask {
 public:
  Task(DrivenClock& clock, SystemdSocket& sd, saflip::rt::Executive& exec) : clock_(clock), sd_(sd), exec_(exec) {}
  void run_cycle(std::int64_t /*now_ns*/) override {
    ++cycles;
    if (cycles > starve_after) {
      clock_.advance(5 * kPeriodNs);
    }
    const int w = sd_.take_watchdogs();
    // 20 starved cycles span 120 periods (2.4 s): from then on every look at the health sees a
    // starved window (the look that straddles the change may still see half the periods run).
    (cycles > starve_after + 20 ? watchdogs_starved : watchdogs_healthy) += w;
    if (cycles == stop_at) {
      exec_.request_stop();
    }
  }
  int cycles = 0;
  int starve_after = 1 << 30;
  int stop_at = 0;
  int watchdogs_healthy = 0;
  int watchdogs_starved = 0;

 private:
  DrivenClock& clock_;
  SystemdSocket& sd_;
  saflip::rt::Executive& exec_;
};

saflip::drivers::systemd::Notifier notifier_for(const SystemdSocket& sd, const char* watchdog_usec) {
  ::setenv("NOTIFY_SOCKET", sd.name().c_str(), 1);
  if (watchdog_usec != nullptr) {
    ::setenv("WATCHDOG_USEC", watchdog_usec, 1);
  } else {
    ::unsetenv("WATCHDOG_USEC");
  }
  ::unsetenv("WATCHDOG_PID");
  saflip::drivers::systemd::Notifier n;
  std::string error;
  EXPECT_TRUE(n.open_from_environment(error)) << error;
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  return n;
}

}  // namespace

TEST(SystemdWatchdog, AHealthyLoopFeedsItEveryHalfPeriod) {
  SystemdSocket sd;
  saflip::drivers::systemd::Notifier n = notifier_for(sd, "2000000");  // WatchdogSec=2s
  DrivenClock clock;
  saflip::rt::Executive exec(clock, {.rate_hz = 50.0});
  Task inner(clock, sd, exec);
  inner.stop_at = 500;  // 10 s of loop
  saflip::fw::SystemdWatchdogTask task(inner, exec, n);
  exec.run(task);
  // The first cycle, then one per second of the 10 s.
  EXPECT_GE(inner.watchdogs_healthy + sd.take_watchdogs(), 10);
  EXPECT_LE(inner.watchdogs_healthy, 11);
  EXPECT_EQ(n.counters().failed, 0U);
}

TEST(SystemdWatchdog, AStarvedLoopStopsFeedingIt) {
  SystemdSocket sd;
  saflip::drivers::systemd::Notifier n = notifier_for(sd, "2000000");
  DrivenClock clock;
  saflip::rt::Executive exec(clock, {.rate_hz = 50.0});
  Task inner(clock, sd, exec);
  inner.starve_after = 100;  // 2 s healthy, then five of every six periods skipped
  inner.stop_at = 300;       // about 10 s more
  saflip::fw::SystemdWatchdogTask task(inner, exec, n);
  exec.run(task);
  EXPECT_GE(inner.watchdogs_healthy, 2);
  EXPECT_GT(exec.health().skipped_periods, 500U);
  EXPECT_EQ(inner.watchdogs_starved + sd.take_watchdogs(), 0);
}

TEST(SystemdWatchdog, WithoutWatchdogSecItOnlyRunsTheCycle) {
  SystemdSocket sd;
  saflip::drivers::systemd::Notifier n = notifier_for(sd, nullptr);
  ASSERT_TRUE(n.enabled());
  DrivenClock clock;
  saflip::rt::Executive exec(clock, {.rate_hz = 50.0});
  Task inner(clock, sd, exec);
  inner.stop_at = 200;
  saflip::fw::SystemdWatchdogTask task(inner, exec, n);
  exec.run(task);
  EXPECT_EQ(inner.cycles, 200);
  EXPECT_EQ(inner.watchdogs_healthy + sd.take_watchdogs(), 0);
  EXPECT_EQ(n.counters().sent, 0U);
}
