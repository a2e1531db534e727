#pragma once
// Real-time set-up a main calls on the loop's thread before Executive::run() (DESIGN 6,
// notes/realtime-linux.md): lock memory, prefault the stack, keep malloc from returning memory to
// the kernel, SCHED_FIFO and CPU affinity, and a stop on SIGINT / SIGTERM.
//
// Each step returns what happened with a clear warning when it could not be applied (typically
// EPERM: no CAP_SYS_NICE / CAP_IPC_LOCK, or RLIMIT_RTPRIO / RLIMIT_MEMLOCK too small). None of
// them ends the program: a flight on a machine without the privileges is slower to wake, not
// wrong; the main decides what to print and whether its configuration demanded it.
//
// Thread context: start-up, on the thread that will run the loop (priority and affinity apply to
// the calling thread). Allocates (the messages); never throws.

#include <cstddef>
#include <string>
#include <vector>

namespace saflip::rt {

class Executive;

struct SetupStep {
  const char* name = "";  // "mlockall", "stack prefault", ...
  bool applied = false;
  int error_number = 0;  // errno when it failed, else 0
  std::string message;   // what was done, or the warning: what failed, why, and how to allow it
};

/// mlockall(MCL_CURRENT | MCL_FUTURE).
SetupStep lock_memory();
/// Touches `bytes` of stack (one write per page) below the caller's frame so the loop never faults
/// on its stack; at most kMaxStackPrefaultBytes.
inline constexpr std::size_t kMaxStackPrefaultBytes = std::size_t{4} << 20;
SetupStep prefault_stack(std::size_t bytes);
/// mallopt(M_TRIM_THRESHOLD, -1) and mallopt(M_MMAP_MAX, 0): memory freed at start-up stays mapped
/// (and locked), so a later allocation of the same size does not fault (LinuxCNC's uspace does
/// the same).
SetupStep keep_heap_mapped();
/// SCHED_FIFO at `priority` for the calling thread (1..99 on Linux).
SetupStep set_fifo_priority(int priority);
/// Pins the calling thread to one CPU.
SetupStep set_cpu_affinity(int cpu);

struct RtOptions {
  bool lock_memory = true;
  std::size_t prefault_stack_bytes = std::size_t{256} << 10;  // 0: none
  bool keep_heap_mapped = true;
  int fifo_priority = 0;  // 0: stay SCHED_OTHER
  int cpu = -1;           // -1: no affinity
};

/// Every step the options ask for, in the order above.
std::vector<SetupStep> apply_rt_options(const RtOptions& options);

/// Installs SIGINT and SIGTERM handlers that call executive.request_stop() (async-signal-safe).
/// One executive at a time; a second call replaces the first. False (errno set) when sigaction
/// fails.
bool stop_on_signals(Executive& executive);
/// Restores the default actions and forgets the executive.
void reset_stop_signals();

}  // namespace saflip::rt
