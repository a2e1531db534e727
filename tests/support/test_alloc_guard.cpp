// The guard itself must catch what it claims to catch, or every "allocation-free" test built on
// it proves nothing.
#include <sys/mman.h>

#include <array>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "saflip/test/alloc_guard.hpp"

namespace {

// Escapes a pointer so the compiler cannot elide the allocation that produced it.
void* volatile g_sink = nullptr;

TEST(AllocGuard, GivenVectorPushBack_WhenGuarded_ThenAllocationCounted) {
  std::vector<int> v;
  saflip::test::AllocGuard guard;
  v.push_back(42);
  g_sink = v.data();
  const auto s = guard.stop();
  EXPECT_GE(s.allocations, 1U);
  EXPECT_FALSE(saflip::test::no_alloc(s));
}

TEST(AllocGuard, GivenStringBuild_WhenGuarded_ThenAllocationCounted) {
  saflip::test::AllocGuard guard;
  std::string s = "a string well beyond the small-string buffer";
  s += std::to_string(12345);
  g_sink = s.data();
  const auto st = guard.stop();
  EXPECT_GE(st.allocations, 1U);
  EXPECT_GE(st.deallocations, 0U);
  EXPECT_FALSE(saflip::test::no_alloc_no_fault(st));
}

TEST(AllocGuard, GivenFreeOfEarlierAllocation_WhenGuarded_ThenDeallocationCounted) {
  auto p = std::make_unique<std::array<char, 256>>();
  g_sink = p.get();
  saflip::test::AllocGuard guard;
  p.reset();
  const auto s = guard.stop();
  EXPECT_EQ(s.allocations, 0U);
  EXPECT_EQ(s.deallocations, 1U);
  EXPECT_FALSE(saflip::test::no_alloc(s));
}

TEST(AllocGuard, GivenAlignedAndNothrowNew_WhenGuarded_ThenEachCounted) {
  struct alignas(64) Wide {
    char bytes[64];
  };
  saflip::test::AllocGuard guard;
  auto* a = new Wide;
  g_sink = a;
  auto* b = new (std::nothrow) int[7];
  g_sink = b;
  delete a;
  delete[] b;
  const auto s = guard.stop();
  EXPECT_EQ(s.allocations, 2U);
  EXPECT_EQ(s.deallocations, 2U);
}

TEST(AllocGuard, GivenPreallocatedLoop_WhenGuarded_ThenNoAllocationNoFault) {
  std::vector<double> buf(4096);
  auto run = [&buf] {
    for (std::size_t i = 0; i < buf.size(); ++i) {
      buf[i] = buf[i] * 0.5 + static_cast<double>(i);
    }
  };
  run();  // first touch happens before the guarded scope
  saflip::test::AllocGuard guard;
  for (int k = 0; k < 100; ++k) {
    run();
  }
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(guard.stop()));
  g_sink = buf.data();
}

TEST(AllocGuard, GivenFreshMappedPages_WhenTouched_ThenMinorFaultsCounted) {
  constexpr std::size_t kBytes = std::size_t{64} * 4096;
  void* m = mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(m, MAP_FAILED);
  auto* bytes = static_cast<volatile char*>(m);
  saflip::test::AllocGuard guard;
  for (std::size_t i = 0; i < kBytes; i += 4096) {
    bytes[i] = 1;
  }
  const auto s = guard.stop();
  munmap(m, kBytes);
  EXPECT_EQ(s.allocations, 0U);
  EXPECT_GE(s.minor_faults, 32);
  // Under an emulator (SAFLIP_TEST_FAULTS_UNRELIABLE=1) the verdict ignores faults by design; the
  // count above still shows the guard reads them.
  const char* emulated = std::getenv("SAFLIP_TEST_FAULTS_UNRELIABLE");
  if (emulated == nullptr || emulated[0] != '1') {
    EXPECT_FALSE(saflip::test::no_alloc_no_fault(s));
  }
}

TEST(AllocGuard, GivenAllocationBeforeTheGuard_WhenGuardStarts_ThenNotCounted) {
  // Only what happens inside the scope counts: the allocation above is not charged to it.
  auto p = std::make_unique<int>(3);
  g_sink = p.get();
  saflip::test::AllocGuard guard;
  EXPECT_TRUE(saflip::test::no_alloc(guard.stop()));
}

}  // namespace
