#include "saflip/rt/rt_setup.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>

#include "saflip/rt/executive.hpp"

namespace saflip::rt {
namespace {

SetupStep failed(const char* name, int err, const std::string& what, const char* how) {
  SetupStep s;
  s.name = name;
  s.applied = false;
  s.error_number = err;
  s.message = std::string(name) + ": " + what + ": " + std::strerror(err) + "; " + how;
  return s;
}

SetupStep done(const char* name, const std::string& what) {
  SetupStep s;
  s.name = name;
  s.applied = true;
  s.message = std::string(name) + ": " + what;
  return s;
}

// Touches one byte per page of a stack array; noinline so the array is this frame's, below the
// caller's, and volatile so the writes are not elided.
// Returns a byte read back so the array is used.
[[gnu::noinline]] unsigned char touch_stack(std::size_t bytes) {
  volatile unsigned char stack[kMaxStackPrefaultBytes];
  const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  stack[0] = 0;
  for (std::size_t i = 0; i < bytes; i += page) {
    stack[i] = 0;
  }
  return stack[0];
}

std::atomic<Executive*> g_stop_target{nullptr};
static_assert(std::atomic<Executive*>::is_always_lock_free, "the signal handler must not take a lock");

extern "C" void on_stop_signal(int /*signal*/) {
  Executive* e = g_stop_target.load(std::memory_order_relaxed);
  if (e != nullptr) {
    e->request_stop();
  }
}

}  // namespace

SetupStep lock_memory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    const int err = errno;
    return failed("mlockall", err, "memory not locked, the loop may page-fault",
                  "allow it with CAP_IPC_LOCK or a larger RLIMIT_MEMLOCK (LimitMEMLOCK=infinity in the unit)");
  }
  return done("mlockall", "current and future pages locked");
}

SetupStep prefault_stack(std::size_t bytes) {
  if (bytes > kMaxStackPrefaultBytes) {
    SetupStep s = done("stack prefault", "");
    (void)touch_stack(kMaxStackPrefaultBytes);
    s.message = "stack prefault: " + std::to_string(bytes >> 10) + " KiB asked, " +
                std::to_string(kMaxStackPrefaultBytes >> 10) + " KiB (the most) touched";
    return s;
  }
  (void)touch_stack(bytes);
  return done("stack prefault", std::to_string(bytes >> 10) + " KiB touched");
}

SetupStep keep_heap_mapped() {
  if (mallopt(M_TRIM_THRESHOLD, -1) == 0 || mallopt(M_MMAP_MAX, 0) == 0) {
    SetupStep s;
    s.name = "malloc tuning";
    s.message = "malloc tuning: mallopt refused; freed memory may return to the kernel and fault again";
    return s;
  }
  return done("malloc tuning", "freed memory stays mapped (no trim, no mmap)");
}

SetupStep set_fifo_priority(int priority) {
  const int lo = sched_get_priority_min(SCHED_FIFO);
  const int hi = sched_get_priority_max(SCHED_FIFO);
  if (priority < lo || priority > hi) {
    return failed("SCHED_FIFO", EINVAL,
                  "priority " + std::to_string(priority) + " outside " + std::to_string(lo) + ".." + std::to_string(hi),
                  "staying SCHED_OTHER");
  }
  sched_param p{};
  p.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  if (err != 0) {
    return failed("SCHED_FIFO", err, "priority " + std::to_string(priority) + " not set, staying SCHED_OTHER",
                  "allow it with CAP_SYS_NICE or RLIMIT_RTPRIO (LimitRTPRIO=99 in the unit)");
  }
  return done("SCHED_FIFO", "priority " + std::to_string(priority));
}

SetupStep set_cpu_affinity(int cpu) {
  const long cpus = sysconf(_SC_NPROCESSORS_CONF);
  if (cpu < 0 || cpu >= CPU_SETSIZE || (cpus > 0 && cpu >= cpus)) {
    return failed("CPU affinity", EINVAL,
                  "CPU " + std::to_string(cpu) + " does not exist (" + std::to_string(cpus) + " configured)",
                  "not pinned");
  }
  cpu_set_t set{};
  CPU_ZERO(&set);
  CPU_SET(static_cast<std::size_t>(cpu), &set);
  const int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
  if (err != 0) {
    return failed("CPU affinity", err, "not pinned to CPU " + std::to_string(cpu),
                  "check the CPU is online and allowed (cpuset, systemd CPUAffinity=)");
  }
  return done("CPU affinity", "pinned to CPU " + std::to_string(cpu));
}

std::vector<SetupStep> apply_rt_options(const RtOptions& options) {
  std::vector<SetupStep> steps;
  if (options.lock_memory) {
    steps.push_back(lock_memory());
  }
  if (options.keep_heap_mapped) {
    steps.push_back(keep_heap_mapped());
  }
  if (options.prefault_stack_bytes > 0) {
    steps.push_back(prefault_stack(options.prefault_stack_bytes));
  }
  if (options.fifo_priority != 0) {
    steps.push_back(set_fifo_priority(options.fifo_priority));
  }
  if (options.cpu >= 0) {
    steps.push_back(set_cpu_affinity(options.cpu));
  }
  return steps;
}

bool stop_on_signals(Executive& executive) {
  g_stop_target.store(&executive, std::memory_order_relaxed);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking call in main returns EINTR and sees the stop
  return sigaction(SIGINT, &sa, nullptr) == 0 && sigaction(SIGTERM, &sa, nullptr) == 0;
}

void reset_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = SIG_DFL;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  g_stop_target.store(nullptr, std::memory_order_relaxed);
}

}  // namespace saflip::rt
