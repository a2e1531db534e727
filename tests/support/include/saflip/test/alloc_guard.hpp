#pragma once
// Counts heap allocations and page faults made by the *current thread* inside a scope, so a test
// can prove a real-time path allocation-free and fault-free (DESIGN 6, 10).
//
// Linking this library replaces malloc, calloc, realloc, free, posix_memalign, aligned_alloc,
// memalign and every form of operator new/delete for the whole test program (glibc removed its
// malloc hooks in 2.34). Under AddressSanitizer, which owns malloc, it installs the sanitizer's
// allocation hooks instead. Page faults come from getrusage(RUSAGE_THREAD).
//
// Usage:
//   run_once();                       // warm up: first-touch faults and lazy init happen here
//   saflip::test::AllocGuard guard;
//   run_once();
//   EXPECT_TRUE(saflip::test::no_alloc_no_fault(guard.stop()));
//
// Thread context: a guard counts only the thread that created it; guards may nest.

#include <gtest/gtest.h>

#include <cstdint>

namespace saflip::test {

struct AllocStats {
  std::uint64_t allocations = 0;    // malloc/calloc/realloc/new and aligned variants
  std::uint64_t deallocations = 0;  // free/delete (of non-null pointers)
  std::uint64_t bytes = 0;          // bytes requested
  long minor_faults = 0;
  long major_faults = 0;
};

class AllocGuard {
 public:
  AllocGuard();
  ~AllocGuard();
  AllocGuard(const AllocGuard&) = delete;
  AllocGuard& operator=(const AllocGuard&) = delete;

  /// Ends counting and returns what happened since construction. Further calls return the same.
  AllocStats stop();

 private:
  AllocStats start_{};
  AllocStats result_{};
  bool stopped_ = false;
};

/// Passes when the scope made no allocation, no deallocation and no page fault; otherwise says
/// which and how many.
::testing::AssertionResult no_alloc_no_fault(const AllocStats& s);
/// Passes when the scope made no allocation and no deallocation (faults allowed: for paths that
/// touch caller memory for the first time by design).
::testing::AssertionResult no_alloc(const AllocStats& s);

}  // namespace saflip::test
