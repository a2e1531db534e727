#pragma once
// saflip-fw's task for the executive: the flight application's cycle, followed by systemd's
// watchdog fed from the executive's own health (deploy/saflip-fw.service: Type=notify,
// WatchdogSec=). At most every half watchdog period it sends WATCHDOG=1, and only when at least
// half of the periods since the last look actually ran a cycle; a hung loop (no cycles at all) or
// a starved one (skipping most periods) stops feeding it, and systemd kills and restarts the
// service. Without a watchdog (not under systemd, or no WatchdogSec=) it only runs the cycle.
//
// Real-time thread: no allocation; a notification is one non-blocking sendto().

#include <cstdint>

#include "saflip/rt/cycle_task.hpp"
#include "saflip/rt/executive.hpp"
#include "saflip/systemd/notifier.hpp"

namespace saflip::fw {

class SystemdWatchdogTask final : public rt::CycleTask {
 public:
  SystemdWatchdogTask(rt::CycleTask& inner, const rt::Executive& exec, drivers::systemd::Notifier& notifier)
      : inner_(inner),
        exec_(exec),
        notifier_(notifier),
        half_interval_ns_(static_cast<std::int64_t>(notifier.watchdog_interval_us()) * 500) {}

  void run_cycle(std::int64_t now_ns) override {
    inner_.run_cycle(now_ns);
    if (half_interval_ns_ <= 0 || !notifier_.enabled()) {
      return;
    }
    if (last_ns_ == 0) {
      last_ns_ = now_ns;
      cycles_at_last_ = exec_.health().cycles;
      notifier_.watchdog();
      return;
    }
    if (now_ns - last_ns_ < half_interval_ns_) {
      return;
    }
    const rt::ExecutiveHealth& h = exec_.health();
    const std::int64_t periods = h.period_ns > 0 ? (now_ns - last_ns_) / h.period_ns : 0;
    const std::uint64_t ran = h.cycles - cycles_at_last_;
    last_ns_ = now_ns;
    cycles_at_last_ = h.cycles;
    if (periods > 0 && 2 * ran >= static_cast<std::uint64_t>(periods)) {
      notifier_.watchdog();
    }
  }

 private:
  rt::CycleTask& inner_;
  const rt::Executive& exec_;
  drivers::systemd::Notifier& notifier_;
  std::int64_t half_interval_ns_;
  std::int64_t last_ns_ = 0;
  std::uint64_t cycles_at_last_ = 0;
};

}  // namespace saflip::fw
