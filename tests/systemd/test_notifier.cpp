// Notifier against a real AF_UNIX datagram socket bound here, as systemd binds its own: what
// arrives is exactly what sd_notify(3) specifies, sending never allocates or blocks, and every
// bad address or vanished peer is refused or counted.
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <string>

#include "saflip/systemd/notifier.hpp"
#include "saflip/test/alloc_guard.hpp"

namespace sd = saflip::drivers::systemd;

namespace {

// A bound receiving socket, like the one systemd listens on for the service.
class Receiver {
 public:
  // Empty name: a socket file in a fresh temporary folder; "@name": the abstract namespace.
  explicit Receiver(const std::string& abstract_name = {}) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    EXPECT_GE(fd_, 0) << std::strerror(errno);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    socklen_t len = 0;
    if (abstract_name.empty()) {
      std::array<char, 64> dir_template{};
      std::strncpy(dir_template.data(), "/tmp/saflip_sd_notify_XXXXXX", dir_template.size() - 1);
      EXPECT_NE(::mkdtemp(dir_template.data()), nullptr) << std::strerror(errno);
      dir_ = dir_template.data();
      address_ = dir_ + "/notify";
      std::memcpy(&addr.sun_path[0], address_.data(), address_.size());
      len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address_.size() + 1);
    } else {
      address_ = abstract_name;
      std::memcpy(&addr.sun_path[1], abstract_name.data() + 1, abstract_name.size() - 1);
      len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + abstract_name.size());
    }
    EXPECT_EQ(::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), len), 0) << std::strerror(errno);
  }
  Receiver(const Receiver&) = delete;
  Receiver& operator=(const Receiver&) = delete;
  ~Receiver() { close(); }

  void close() {
    if (fd_ >= 0) {
      ::close(fd_);
      fd_ = -1;
    }
    if (!dir_.empty()) {
      ::unlink(address_.c_str());
      ::rmdir(dir_.c_str());
      dir_.clear();
    }
  }

  // The next datagram, or "<none>" when nothing is queued.
  std::string next() const {
    std::array<char, 512> buf{};
    const ssize_t n = ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT);
    return n < 0 ? std::string("<none>") : std::string(buf.data(), static_cast<std::size_t>(n));
  }

  // Reads and discards what is queued, on the stack (no allocation); returns how many.
  int drain() const {
    std::array<char, 512> buf{};
    int n = 0;
    while (::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT) >= 0) {
      ++n;
    }
    return n;
  }

  [[nodiscard]] const std::string& address() const { return address_; }

 private:
  int fd_ = -1;
  std::string dir_;
  std::string address_;
};

std::string unique_abstract_name() {
  return "@saflip-test-notify-" + std::to_string(::getpid());
}

}  // namespace

TEST(SdNotify, SendsEachStateAsOneDatagramToAPathSocket) {
  Receiver rx;
  sd::Notifier n;
  std::string error;
  ASSERT_TRUE(n.open(rx.address(), error)) << error;
  EXPECT_TRUE(n.enabled());
  EXPECT_TRUE(n.ready());
  EXPECT_TRUE(n.watchdog());
  EXPECT_TRUE(n.status("holding: no OFFBOARD"));
  EXPECT_TRUE(n.notify("STATUS=landing\nWATCHDOG=1"));
  EXPECT_TRUE(n.stopping());
  EXPECT_EQ(rx.next(), "READY=1");
  EXPECT_EQ(rx.next(), "WATCHDOG=1");
  EXPECT_EQ(rx.next(), "STATUS=holding: no OFFBOARD");
  EXPECT_EQ(rx.next(), "STATUS=landing\nWATCHDOG=1");
  EXPECT_EQ(rx.next(), "STOPPING=1");
  EXPECT_EQ(rx.next(), "<none>");
  EXPECT_EQ(n.counters().sent, 5U);
  EXPECT_EQ(n.counters().failed, 0U);
}

TEST(SdNotify, ReachesAnAbstractSocket) {
  Receiver rx(unique_abstract_name());
  sd::Notifier n;
  std::string error;
  ASSERT_TRUE(n.open(rx.address(), error)) << error;
  EXPECT_TRUE(n.ready());
  EXPECT_EQ(rx.next(), "READY=1");
}

TEST(SdNotify, NotifyingNeitherAllocatesNorFaults) {
  Receiver rx;
  sd::Notifier n;
  std::string error;
  ASSERT_TRUE(n.open(rx.address(), error)) << error;
  n.watchdog();  // warm up
  n.status("warm");
  int received = rx.drain();
  saflip::test::AllocGuard guard;
  for (int i = 0; i < 5; ++i) {
    n.watchdog();
    n.status("flying: view 12 of 40");
    received += rx.drain();  // keep the receiver's queue short, as systemd does
  }
  EXPECT_TRUE(saflip::test::no_alloc(guard.stop()));
  EXPECT_EQ(n.counters().sent, 12U);
  EXPECT_EQ(received, 12);
}

TEST(SdNotify, LongStatusIsCutAndCounted) {
  Receiver rx;
  sd::Notifier n;
  std::string error;
  ASSERT_TRUE(n.open(rx.address(), error)) << error;
  const std::string text(sd::Notifier::kMaxStatusBytes + 50, 'x');
  EXPECT_TRUE(n.status(text));
  EXPECT_EQ(rx.next(), "STATUS=" + std::string(sd::Notifier::kMaxStatusBytes, 'x'));
  EXPECT_EQ(n.counters().truncated, 1U);
  EXPECT_TRUE(n.status(""));
  EXPECT_EQ(rx.next(), "STATUS=");
}

TEST(SdNotify, WithoutNotifySocketIsDisabledAndSilent) {
  ASSERT_EQ(::unsetenv("NOTIFY_SOCKET"), 0);
  sd::Notifier n;
  std::string error;
  EXPECT_TRUE(n.open_from_environment(error)) << error;
  EXPECT_FALSE(n.enabled());
  EXPECT_FALSE(n.ready());
  EXPECT_FALSE(n.watchdog());
  EXPECT_EQ(n.counters().sent, 0U);
  EXPECT_EQ(n.counters().failed, 0U);
}

TEST(SdNotify, OpensFromTheEnvironmentSystemdSets) {
  Receiver rx;
  ASSERT_EQ(::setenv("NOTIFY_SOCKET", rx.address().c_str(), 1), 0);
  ASSERT_EQ(::setenv("WATCHDOG_USEC", "500000", 1), 0);
  ASSERT_EQ(::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1), 0);
  sd::Notifier n;
  std::string error;
  EXPECT_TRUE(n.open_from_environment(error)) << error;
  EXPECT_EQ(n.watchdog_interval_us(), 500000U);
  EXPECT_TRUE(n.ready());
  EXPECT_EQ(rx.next(), "READY=1");

  ASSERT_EQ(::setenv("NOTIFY_SOCKET", "relative/path", 1), 0);
  sd::Notifier bad;
  EXPECT_FALSE(bad.open_from_environment(error));
  EXPECT_NE(error.find("NOTIFY_SOCKET"), std::string::npos) << error;
  EXPECT_NE(error.find("expected"), std::string::npos) << error;
  EXPECT_FALSE(bad.enabled());
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
}

TEST(SdNotify, RefusesAddressesItCannotUse) {
  sd::Notifier n;
  std::string error;
  for (const std::string& address :
       {std::string(), std::string("@"), std::string("notify"), std::string("vsock:2:1234"),
        "/" + std::string(200, 'p'), "@" + std::string(200, 'a')}) {
    error.clear();
    EXPECT_FALSE(n.open(address, error)) << address;
    EXPECT_NE(error.find("expected"), std::string::npos) << address << ": " << error;
    EXPECT_FALSE(n.enabled());
  }
}

TEST(SdNotify, VanishedSystemdIsCountedNotFatal) {
  Receiver rx;
  sd::Notifier n;
  std::string error;
  ASSERT_TRUE(n.open(rx.address(), error)) << error;
  rx.close();  // the socket file is gone
  EXPECT_FALSE(n.watchdog());
  EXPECT_FALSE(n.watchdog());
  EXPECT_EQ(n.counters().failed, 2U);
  EXPECT_NE(n.counters().last_errno, 0);
}

TEST(SdNotify, FullReceiverNeverBlocksTheSender) {
  Receiver rx(unique_abstract_name() + "-full");
  sd::Notifier n;
  std::string error;
  ASSERT_TRUE(n.open(rx.address(), error)) << error;
  // Nobody reads: the receiver's queue fills within a few hundred datagrams, and from then on each
  // send fails at once with EAGAIN instead of waiting.
  int sends = 0;
  while (n.watchdog() && sends < 100000) {
    ++sends;
  }
  EXPECT_LT(sends, 100000);
  EXPECT_EQ(n.counters().failed, 1U);
  EXPECT_TRUE(n.counters().last_errno == EAGAIN || n.counters().last_errno == EWOULDBLOCK)
      << std::strerror(n.counters().last_errno);
  EXPECT_EQ(rx.next(), "WATCHDOG=1");  // what was queued is intact
}

TEST(SdNotify, WatchdogPeriodOnlyForThisProcess) {
  EXPECT_EQ(sd::parse_watchdog_usec("2000000", nullptr, 42), 2000000U);
  EXPECT_EQ(sd::parse_watchdog_usec("2000000", "42", 42), 2000000U);
  EXPECT_EQ(sd::parse_watchdog_usec("2000000", "43", 42), 0U);  // meant for another process
  EXPECT_EQ(sd::parse_watchdog_usec("2000000", "x", 42), 0U);
  EXPECT_EQ(sd::parse_watchdog_usec(nullptr, "42", 42), 0U);
  EXPECT_EQ(sd::parse_watchdog_usec("", nullptr, 42), 0U);
  EXPECT_EQ(sd::parse_watchdog_usec("0", nullptr, 42), 0U);
  EXPECT_EQ(sd::parse_watchdog_usec("12s", nullptr, 42), 0U);
  EXPECT_EQ(sd::parse_watchdog_usec("-5", nullptr, 42), 0U);
  EXPECT_EQ(sd::parse_watchdog_usec("99999999999999999999999", nullptr, 42), 0U);
}
