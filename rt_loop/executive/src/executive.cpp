#include "saflip/rt/executive.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>

namespace saflip::rt {

const char* to_string(RunEnd e) {
  switch (e) {
    case RunEnd::kStopRequested:
      return "stop requested";
    case RunEnd::kMaxCycles:
      return "max cycles reached";
    case RunEnd::kBadConfig:
      return "bad configuration";
  }
  return "unknown";
}

std::string to_text(const ExecutiveHealth& h) {
  char buf[512];
  const auto us = [](std::int64_t ns) { return static_cast<double>(ns) * 1e-3; };
  std::snprintf(buf, sizeof buf,
                "executive: %.1f Hz, %" PRIu64 " cycles, %" PRIu64 " overruns (%" PRIu64 " late wake-ups, %" PRIu64
                " periods skipped); wake-up latency p50 %.1f us p99 %.1f us max %.1f us; cycle time p50 %.1f us p99 "
                "%.1f us max %.1f us",
                h.period_ns > 0 ? 1e9 / static_cast<double>(h.period_ns) : 0.0, h.cycles, h.overruns, h.late_wakeups,
                h.skipped_periods, us(h.wake_latency.p50_ns), us(h.wake_latency.p99_ns), us(h.wake_latency.max_ns),
                us(h.cycle_time.p50_ns), us(h.cycle_time.p99_ns), us(h.cycle_time.max_ns));
  return buf;
}

const char* Executive::check(const ExecutiveConfig& cfg) {
  if (!std::isfinite(cfg.rate_hz) || cfg.rate_hz <= 0.0 || cfg.rate_hz > 100'000.0) {
    return "rate_hz must be a number in (0, 100000]";
  }
  return nullptr;
}

Executive::Executive(hal::Clock& clock, const ExecutiveConfig& cfg) : clock_(clock), cfg_(cfg) {
  if (check(cfg) == nullptr) {
    period_ns_ = std::llround(1e9 / cfg.rate_hz);
    summary_every_ =
        cfg.summary_every > 0 ? cfg.summary_every : static_cast<std::uint32_t>(std::max(1.0, std::round(cfg.rate_hz)));
  }
  health_.period_ns = period_ns_;
}

void Executive::refresh_summary() {
  health_.wake_latency = wake_latency_.summary();
  health_.cycle_time = cycle_time_.summary();
}

RunEnd Executive::run(CycleTask& task) {
  if (period_ns_ <= 0) {
    return RunEnd::kBadConfig;
  }
  std::int64_t deadline = clock_.now_ns() + period_ns_;
  std::uint32_t since_summary = 0;
  RunEnd end = RunEnd::kStopRequested;
  while (true) {
    if (stop_requested()) {
      break;
    }
    if (cfg_.max_cycles > 0 && health_.cycles >= cfg_.max_cycles) {
      end = RunEnd::kMaxCycles;
      break;
    }
    clock_.sleep_until_ns(deadline);
    if (stop_requested()) {  // a signal during the sleep: no cycle after it
      break;
    }
    const std::int64_t wake = clock_.now_ns();
    task.run_cycle(wake);
    const std::int64_t done = clock_.now_ns();

    const std::int64_t latency = wake - deadline;
    wake_latency_.record(latency);
    cycle_time_.record(done - wake);
    ++health_.cycles;
    health_.last_wake_ns = wake;
    health_.last_wake_latency_ns = latency;
    health_.last_cycle_ns = done - wake;
    if (latency > period_ns_) {
      ++health_.late_wakeups;
    }
    // Skip, never catch up: the next deadline is the first one still ahead of the cycle's end.
    std::int64_t next = deadline + period_ns_;
    if (done > next) {
      const std::int64_t missed = (done - next) / period_ns_ + 1;
      next += missed * period_ns_;
      ++health_.overruns;
      health_.skipped_periods += static_cast<std::uint64_t>(missed);
    }
    deadline = next;
    if (++since_summary >= summary_every_) {
      since_summary = 0;
      refresh_summary();
    }
  }
  refresh_summary();
  return end;
}

}  // namespace saflip::rt
