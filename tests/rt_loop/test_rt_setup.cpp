// The real-time set-up a main calls before the loop (notes/realtime-linux.md): each step says what
// it did or warns why not, and none of them ends the program.
#include <gtest/gtest.h>

#include <sched.h>

#include <cerrno>
#include <thread>

#include "saflip/rt/rt_setup.hpp"

namespace {

using saflip::rt::SetupStep;

TEST(RtSetup, GivenStackPrefault_ThenAppliedAndBoundedByTheMaximum) {
  const SetupStep s = saflip::rt::prefault_stack(std::size_t{64} << 10);
  EXPECT_TRUE(s.applied);
  EXPECT_NE(s.message.find("64 KiB"), std::string::npos) << s.message;
  const SetupStep big = saflip::rt::prefault_stack(std::size_t{64} << 20);
  EXPECT_TRUE(big.applied);
  EXPECT_NE(big.message.find("the most"), std::string::npos) << big.message;
}

TEST(RtSetup, GivenAPriorityOutsideFifosRange_ThenNotAppliedWithEinvalAndTheRangeNamed) {
  const SetupStep s = saflip::rt::set_fifo_priority(0);
  EXPECT_FALSE(s.applied);
  EXPECT_EQ(s.error_number, EINVAL);
  EXPECT_NE(s.message.find("1..99"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("staying SCHED_OTHER"), std::string::npos) << s.message;
}

TEST(RtSetup, GivenAValidPriority_ThenAppliedOrAPermissionWarning) {
  // On a thread of its own: the test's main thread must not become SCHED_FIFO.
  SetupStep s;
  int policy = -1;
  std::thread t([&] {
    s = saflip::rt::set_fifo_priority(10);
    sched_param p{};
    pthread_getschedparam(pthread_self(), &policy, &p);
  });
  t.join();
  if (s.applied) {
    EXPECT_EQ(policy, SCHED_FIFO);
  } else {
    EXPECT_EQ(s.error_number, EPERM) << s.message;
    EXPECT_NE(s.message.find("CAP_SYS_NICE"), std::string::npos) << s.message;
  }
}

TEST(RtSetup, GivenAffinity_ThenAnAllowedCpuIsPinnedAndANonexistentOneRefused) {
  cpu_set_t allowed;
  ASSERT_EQ(sched_getaffinity(0, sizeof allowed, &allowed), 0);
  int cpu = 0;
  while (!CPU_ISSET(static_cast<std::size_t>(cpu), &allowed)) {
    ++cpu;
  }
  SetupStep s;
  std::thread t([&] { s = saflip::rt::set_cpu_affinity(cpu); });
  t.join();
  EXPECT_TRUE(s.applied) << s.message;
  const SetupStep bad = saflip::rt::set_cpu_affinity(100'000);
  EXPECT_FALSE(bad.applied);
  EXPECT_NE(bad.message.find("does not exist"), std::string::npos) << bad.message;
  EXPECT_FALSE(saflip::rt::set_cpu_affinity(-1).applied);
}

TEST(RtSetup, GivenOptions_ThenOnlyTheAskedStepsInOrder) {
  saflip::rt::RtOptions o;
  o.lock_memory = false;  // mlockall would lock this whole test process (and ASan's shadow)
  o.keep_heap_mapped = true;
  o.prefault_stack_bytes = std::size_t{16} << 10;
  o.fifo_priority = 0;
  o.cpu = -1;
  const auto steps = saflip::rt::apply_rt_options(o);
  ASSERT_EQ(steps.size(), 2U);
  EXPECT_STREQ(steps[0].name, "malloc tuning");
  EXPECT_STREQ(steps[1].name, "stack prefault");
  EXPECT_TRUE(steps[1].applied) << steps[1].message;
  // mallopt is glibc's: under AddressSanitizer, which owns malloc, it is refused, with a warning.
  EXPECT_FALSE(steps[0].message.empty());
}

}  // namespace
