// drivers/linux: timespec <-> ns, the kernel-timestamp mapping, the file-descriptor owner, and the
// MonotonicClock the firmware's executive sleeps on (absolute deadlines, EINTR resumed).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <thread>

#include "saflip/linux/monotonic_clock.hpp"
#include "saflip/linux/time.hpp"
#include "saflip/linux/unique_fd.hpp"

namespace {

namespace lx = saflip::drivers::linux;

TEST(LinuxTime, GivenNanoseconds_ThenTimespecRoundTripsWithNsecInRangeForNegativeTimesToo) {
  for (const std::int64_t ns :
       {std::int64_t{0}, std::int64_t{1}, std::int64_t{999'999'999}, std::int64_t{1'000'000'000},
        std::int64_t{1'234'567'890'123}, std::int64_t{-1}, std::int64_t{-1'500'000'000}}) {
    const timespec ts = lx::to_timespec(ns);
    EXPECT_GE(ts.tv_nsec, 0) << ns;
    EXPECT_LT(ts.tv_nsec, 1'000'000'000) << ns;
    EXPECT_EQ(lx::to_ns(ts), ns);
  }
  const timespec minus_one = lx::to_timespec(-1);
  EXPECT_EQ(minus_one.tv_sec, -1);
  EXPECT_EQ(minus_one.tv_nsec, 999'999'999);
}

TEST(LinuxTime, GivenARealtimeKernelStamp_ThenMappedOntoMonotonicByTheMeasuredOffset) {
  const std::int64_t offset = lx::realtime_minus_monotonic_ns();
  // A packet stamped by the kernel "now" in CLOCK_REALTIME lands at "now" on CLOCK_MONOTONIC.
  const std::int64_t mono_before = lx::monotonic_ns();
  const timespec real_now = lx::to_timespec(lx::clock_ns(CLOCK_REALTIME));
  const std::int64_t mono_after = lx::monotonic_ns();
  const std::int64_t mapped = lx::kernel_stamp_to_monotonic_ns(real_now, offset);
  // Bounded by the reads around it, widened by the offset's own read time (well under 1 ms
  // unless the wall clock was stepped between the two lines).
  EXPECT_GE(mapped, mono_before - 1'000'000);
  EXPECT_LE(mapped, mono_after + 1'000'000);
  EXPECT_EQ(lx::kernel_stamp_to_monotonic_ns(lx::to_timespec(5'000), 1'000), 4'000);
  EXPECT_EQ(lx::clock_ns(static_cast<clockid_t>(-1000)), -1) << "a clock that does not exist";
}

TEST(UniqueFd, GivenAnOwnedDescriptor_WhenMovedAndReset_ThenClosedExactlyOnce) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const int read_end = fds[0];
  {
    lx::UniqueFd a(read_end);
    lx::UniqueFd b(std::move(a));
    EXPECT_FALSE(a.valid());  // the moved-from owner holds nothing
    EXPECT_EQ(b.get(), read_end);
    lx::UniqueFd c;
    c = std::move(b);
    EXPECT_TRUE(c);
    EXPECT_NE(fcntl(read_end, F_GETFD), -1) << "still open while owned";
  }
  EXPECT_EQ(fcntl(read_end, F_GETFD), -1) << "closed when the owner went";
  lx::UniqueFd w(fds[1]);
  const int raw = w.release();
  EXPECT_FALSE(w.valid());
  EXPECT_NE(fcntl(raw, F_GETFD), -1) << "release() does not close";
  w.reset(raw);
  w.reset();
  EXPECT_EQ(fcntl(raw, F_GETFD), -1);
}

TEST(MonotonicClock, GivenADeadline_ThenSleepReturnsAtOrAfterItAndAtOnceForOnePassed) {
  lx::MonotonicClock clock;
  const std::int64_t deadline = clock.now_ns() + 5'000'000;
  clock.sleep_until_ns(deadline);
  EXPECT_GE(clock.now_ns(), deadline);
  const std::int64_t past = clock.now_ns() - 1'000'000'000;
  clock.sleep_until_ns(past);  // returns without sleeping: nothing to assert but that it returns
  clock.sleep_until_ns(-5);    // refused by the kernel (negative): returns too
  EXPECT_GE(clock.now_ns(), deadline);
}

extern "C" void ignore_signal(int /*signal*/) {}

TEST(MonotonicClock, GivenSignalsDuringTheSleep_ThenItResumesToTheSameDeadline) {
  struct sigaction sa {};
  sa.sa_handler = ignore_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: clock_nanosleep returns EINTR
  struct sigaction old {};
  ASSERT_EQ(sigaction(SIGUSR1, &sa, &old), 0);
  lx::MonotonicClock clock;
  const pthread_t sleeper = pthread_self();
  std::atomic<bool> awake{false};
  std::thread poker([&] {
    while (!awake.load()) {
      pthread_kill(sleeper, SIGUSR1);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  const std::int64_t deadline = clock.now_ns() + 200'000'000;
  clock.sleep_until_ns(deadline);
  const std::int64_t woke = clock.now_ns();
  awake = true;
  poker.join();
  sigaction(SIGUSR1, &old, nullptr);
  EXPECT_GE(woke, deadline) << "an interrupted sleep must not return early";
  EXPECT_GE(clock.interrupted_sleeps(), 1U);
}

}  // namespace
