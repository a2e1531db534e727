#include "saflip/test/alloc_guard.hpp"

#include <sys/resource.h>

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define SAFLIP_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SAFLIP_ASAN 1
#endif
#endif

#ifdef SAFLIP_ASAN
#include <sanitizer/allocator_interface.h>
#endif

namespace {

// Plain thread-locals with constant initialisers: static TLS, no allocation on first access.
thread_local int t_active = 0;
thread_local std::uint64_t t_allocations = 0;
thread_local std::uint64_t t_deallocations = 0;
thread_local std::uint64_t t_bytes = 0;

inline void note_alloc(std::size_t n) {
  if (t_active > 0) {
    ++t_allocations;
    t_bytes += n;
  }
}
inline void note_free(const volatile void* p) {
  if (t_active > 0 && p != nullptr) {
    ++t_deallocations;
  }
}

void read_faults(long& minor, long& major) {
  rusage ru{};
  getrusage(RUSAGE_THREAD, &ru);
  minor = ru.ru_minflt;
  major = ru.ru_majflt;
}

}  // namespace

#ifdef SAFLIP_ASAN
namespace {
void asan_malloc_hook(const volatile void* /*p*/, std::size_t n) {
  note_alloc(n);
}
void asan_free_hook(const volatile void* p) {
  note_free(p);
}
struct HookInstaller {
  HookInstaller() { __sanitizer_install_malloc_and_free_hooks(asan_malloc_hook, asan_free_hook); }
};
const HookInstaller g_hooks;
}  // namespace
#else
// Interpose the C allocator. glibc exports its real implementation under __libc_* names.
// NOLINTBEGIN(bugprone-reserved-identifier): glibc's own names, and the C allocator's.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  note_alloc(n);
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t n) {
  note_alloc(count * n);
  return __libc_calloc(count, n);
}
void* realloc(void* p, std::size_t n) {
  note_alloc(n);
  return __libc_realloc(p, n);
}
void free(void* p) {
  note_free(p);
  __libc_free(p);
}
void* memalign(std::size_t alignment, std::size_t n) {
  note_alloc(n);
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  note_alloc(n);
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) {
    return EINVAL;
  }
  note_alloc(n);
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) {
    return ENOMEM;
  }
  *out = p;
  return 0;
}
}  // extern "C"
// NOLINTEND(bugprone-reserved-identifier)

// Every operator new/delete form goes through the interposed functions above, so each is
// counted exactly once.
namespace {
void* new_or_throw(std::size_t n) {
  void* p = malloc(n == 0 ? 1 : n);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
void* aligned_new_or_throw(std::size_t n, std::align_val_t a) {
  void* p = aligned_alloc(static_cast<std::size_t>(a), n == 0 ? 1 : n);
  if (p == nullptr) {
    throw std::bad_alloc();
  }
  return p;
}
}  // namespace

void* operator new(std::size_t n) {
  return new_or_throw(n);
}
void* operator new[](std::size_t n) {
  return new_or_throw(n);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return malloc(n == 0 ? 1 : n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  return aligned_new_or_throw(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return aligned_new_or_throw(n, a);
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return aligned_alloc(static_cast<std::size_t>(a), n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return aligned_alloc(static_cast<std::size_t>(a), n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept {
  free(p);
}
void operator delete[](void* p) noexcept {
  free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  free(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  free(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  free(p);
}
#endif

namespace saflip::test {

AllocGuard::AllocGuard() {
  start_.allocations = t_allocations;
  start_.deallocations = t_deallocations;
  start_.bytes = t_bytes;
  read_faults(start_.minor_faults, start_.major_faults);
  ++t_active;
}

AllocGuard::~AllocGuard() {
  stop();
}

AllocStats AllocGuard::stop() {
  if (!stopped_) {
    long minor = 0;
    long major = 0;
    read_faults(minor, major);
    --t_active;
    stopped_ = true;
    result_.allocations = t_allocations - start_.allocations;
    result_.deallocations = t_deallocations - start_.deallocations;
    result_.bytes = t_bytes - start_.bytes;
    result_.minor_faults = minor - start_.minor_faults;
    result_.major_faults = major - start_.major_faults;
  }
  return result_;
}

::testing::AssertionResult no_alloc(const AllocStats& s) {
  if (s.allocations == 0 && s.deallocations == 0) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << s.allocations << " allocation(s) of " << s.bytes << " bytes and "
                                       << s.deallocations << " deallocation(s) in a guarded scope";
}

::testing::AssertionResult no_alloc_no_fault(const AllocStats& s) {
  ::testing::AssertionResult a = no_alloc(s);
  if (!a) {
    return a;
  }
  if (s.minor_faults == 0 && s.major_faults == 0) {
    return ::testing::AssertionSuccess();
  }
  // Under a user-mode emulator (qemu-aarch64, the aarch64 cross build's tests) getrusage reports
  // the emulator process's faults, which include its own translation of new code blocks: only
  // the allocation count says something there. The aarch64 test preset sets this; the native
  // and NUC runs count faults.
  const char* emulated = std::getenv("SAFLIP_TEST_FAULTS_UNRELIABLE");
  if (emulated != nullptr && emulated[0] == '1') {
    return ::testing::AssertionSuccess() << "(page faults not counted under an emulator)";
  }
  return ::testing::AssertionFailure() << s.minor_faults << " minor and " << s.major_faults
                                       << " major page fault(s) in a guarded scope";
}

}  // namespace saflip::test
