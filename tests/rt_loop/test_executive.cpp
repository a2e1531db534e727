// The executive's pacing, overrun policy, measurements and stop (DESIGN 6): with a scripted clock
// for exact figures, and with the real MonotonicClock for the signal stop and the proof that a
// cycle of the loop neither allocates nor page-faults.
#include <gtest/gtest.h>

#include <pthread.h>

#include <atomic>
#include <csignal>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "saflip/linux/monotonic_clock.hpp"
#include "saflip/rt/executive.hpp"
#include "saflip/rt/rt_setup.hpp"
#include "saflip/test/alloc_guard.hpp"

namespace {

using saflip::rt::CycleTask;
using saflip::rt::Executive;
using saflip::rt::ExecutiveConfig;
using saflip::rt::RunEnd;

constexpr std::int64_t kT0 = 1'000'000'000;
constexpr std::int64_t kPeriod = 20'000'000;  // 50 Hz

// Time moves only when the executive sleeps (to the deadline plus a scripted oversleep) or when
// the task says its cycle took time.
class ScriptedClock final : public saflip::hal::Clock {
 public:
  [[nodiscard]] std::int64_t now_ns() const override { return now; }
  void sleep_until_ns(std::int64_t t_ns) override {
    sleeps.push_back(t_ns);
    const std::size_t i = sleeps.size() - 1;
    now = std::max(now, t_ns) + (i < oversleep_ns.size() ? oversleep_ns[i] : 0);
  }
  std::int64_t now = kT0;
  std::vector<std::int64_t> sleeps;        // every deadline asked for
  std::vector<std::int64_t> oversleep_ns;  // per sleep, how late it wakes
};

class ScriptedTask final : public CycleTask {
 public:
  ScriptedTask(ScriptedClock& clock, Executive* exec) : clock_(clock), exec_(exec) {}
  void run_cycle(std::int64_t now_ns) override {
    wakes.push_back(now_ns);
    const std::size_t i = wakes.size() - 1;
    if (i < cost_ns.size()) {
      clock_.now += cost_ns[i];
    }
    if (exec_ != nullptr) {
      seen_counts.push_back(exec_->health().wake_latency.count);
      if (wakes.size() == stop_after) {
        exec_->request_stop();
      }
    }
  }
  std::vector<std::int64_t> wakes;
  std::vector<std::int64_t> cost_ns;  // per cycle, how long it takes
  std::vector<std::uint64_t> seen_counts;
  std::size_t stop_after = 0;

 private:
  ScriptedClock& clock_;
  Executive* exec_;
};

TEST(Executive, GivenOnTimeCycles_ThenAbsoluteDeadlinesOnePeriodApartFromStart) {
  ScriptedClock clock;
  clock.now = kT0 + 123;  // not on any grid: deadlines are relative to the start
  auto exec = std::make_unique<Executive>(clock, ExecutiveConfig{50.0, 10, 0});
  ScriptedTask task(clock, nullptr);
  task.cost_ns.assign(10, 3'000'000);  // 3 ms each: must not push the next deadline out
  EXPECT_EQ(exec->run(task), RunEnd::kMaxCycles);
  ASSERT_EQ(clock.sleeps.size(), 10U);
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_EQ(clock.sleeps[k], kT0 + 123 + static_cast<std::int64_t>(k + 1) * kPeriod) << k;
    EXPECT_EQ(task.wakes[k], clock.sleeps[k]);
  }
  const auto& h = exec->health();
  EXPECT_EQ(h.cycles, 10U);
  EXPECT_EQ(h.overruns, 0U);
  EXPECT_EQ(h.skipped_periods, 0U);
  EXPECT_EQ(h.period_ns, kPeriod);
  EXPECT_EQ(h.cycle_time.max_ns, 3'000'000);
  EXPECT_EQ(h.wake_latency.max_ns, 0);
}

TEST(Executive, GivenACycleLongerThanTwoPeriods_ThenOneOverrunAndMissedDeadlinesSkippedNotCaughtUp) {
  ScriptedClock clock;
  auto exec = std::make_unique<Executive>(clock, ExecutiveConfig{50.0, 6, 0});
  ScriptedTask task(clock, nullptr);
  task.cost_ns = {0, 0, 50'000'000, 0, 0, 0};  // the third cycle takes 2.5 periods
  exec->run(task);
  const std::int64_t d3 = kT0 + 3 * kPeriod;
  ASSERT_EQ(clock.sleeps.size(), 6U);
  EXPECT_EQ(clock.sleeps[2], d3);
  // It ended at d3 + 50 ms: d3 + 20 and d3 + 40 are gone, the next cycle waits for d3 + 60.
  EXPECT_EQ(clock.sleeps[3], d3 + 3 * kPeriod);
  EXPECT_EQ(clock.sleeps[4], d3 + 4 * kPeriod);
  for (std::size_t k = 1; k < clock.sleeps.size(); ++k) {
    EXPECT_GE(clock.sleeps[k] - clock.sleeps[k - 1], kPeriod) << "no back-to-back catch-up cycles";
  }
  const auto& h = exec->health();
  EXPECT_EQ(h.overruns, 1U);
  EXPECT_EQ(h.skipped_periods, 2U);
  EXPECT_EQ(h.late_wakeups, 0U);
  EXPECT_EQ(h.cycle_time.max_ns, 50'000'000);
}

TEST(Executive, GivenAWakeUpLaterThanOnePeriod_ThenCountedLateAndOverrunAndTheGridKept) {
  ScriptedClock clock;
  clock.oversleep_ns = {150'000, 150'000, 45'000'000, 150'000, 150'000};
  auto exec = std::make_unique<Executive>(clock, ExecutiveConfig{50.0, 5, 0});
  ScriptedTask task(clock, nullptr);
  exec->run(task);
  const auto& h = exec->health();
  EXPECT_EQ(h.late_wakeups, 1U);
  EXPECT_EQ(h.overruns, 1U);
  EXPECT_EQ(h.skipped_periods, 2U);               // woke at d + 45 ms: d + 20 and d + 40 are skipped
  EXPECT_EQ(clock.sleeps[3], kT0 + 6 * kPeriod);  // still on the start's grid
  EXPECT_EQ(h.wake_latency.count, 5U);
  EXPECT_EQ(h.wake_latency.p50_ns, 150'999);  // the 1 us bin of 150 us, upper edge
  EXPECT_EQ(h.wake_latency.max_ns, 45'000'000);
  EXPECT_EQ(h.last_wake_latency_ns, 150'000);
}

TEST(Executive, GivenLatencies_ThenHealthFiguresMatchTheHistogram) {
  ScriptedClock clock;
  clock.oversleep_ns.assign(100, 10'000);  // 10 us
  clock.oversleep_ns[40] = 700'000;        // two at 700 us: the 99th of 100 is one of them
  clock.oversleep_ns[80] = 700'000;
  auto exec = std::make_unique<Executive>(clock, ExecutiveConfig{50.0, 100, 0});
  ScriptedTask task(clock, nullptr);
  exec->run(task);
  const auto& h = exec->health();
  EXPECT_EQ(h.wake_latency.count, 100U);
  EXPECT_EQ(h.wake_latency.p50_ns, 10'999);
  EXPECT_EQ(h.wake_latency.p99_ns, 700'000);  // bin edge 700 999, capped at the exact maximum
  EXPECT_EQ(h.wake_latency.max_ns, 700'000);
  EXPECT_EQ(h.overruns, 0U);
  const std::string text = saflip::rt::to_text(h);
  EXPECT_NE(text.find("100 cycles"), std::string::npos) << text;
  EXPECT_NE(text.find("p99 700.0 us"), std::string::npos) << text;
}

TEST(Executive, GivenSummaryEveryTenCycles_ThenTheTaskSeesPercentilesRefreshedOnThatBeat) {
  ScriptedClock clock;
  auto exec = std::make_unique<Executive>(clock, ExecutiveConfig{50.0, 25, 10});
  ScriptedTask task(clock, exec.get());
  exec->run(task);
  ASSERT_EQ(task.seen_counts.size(), 25U);
  EXPECT_EQ(task.seen_counts[0], 0U);
  EXPECT_EQ(task.seen_counts[9], 0U);
  EXPECT_EQ(task.seen_counts[10], 10U);
  EXPECT_EQ(task.seen_counts[24], 20U);
  EXPECT_EQ(exec->health().wake_latency.count, 25U);  // and at the end of run()
}

TEST(Executive, GivenStopFromTheTask_ThenNoFurtherCycle) {
  ScriptedClock clock;
  auto exec = std::make_unique<Executive>(clock);
  ScriptedTask task(clock, exec.get());
  task.stop_after = 5;
  EXPECT_EQ(exec->run(task), RunEnd::kStopRequested);
  EXPECT_EQ(task.wakes.size(), 5U);
  EXPECT_EQ(clock.sleeps.size(), 5U);
}

TEST(Executive, GivenStopBeforeRun_ThenReturnsWithoutACycle) {
  ScriptedClock clock;
  auto exec = std::make_unique<Executive>(clock);
  exec->request_stop();
  ScriptedTask task(clock, nullptr);
  EXPECT_EQ(exec->run(task), RunEnd::kStopRequested);
  EXPECT_TRUE(task.wakes.empty());
}

TEST(Executive, GivenBadRates_ThenRefusedWithAMessageAndNothingRuns) {
  for (const double rate : {0.0, -50.0, 1e6, std::numeric_limits<double>::quiet_NaN()}) {
    ExecutiveConfig cfg;
    cfg.rate_hz = rate;
    ASSERT_NE(Executive::check(cfg), nullptr) << rate;
    EXPECT_NE(std::string(Executive::check(cfg)).find("rate_hz"), std::string::npos);
    ScriptedClock clock;
    auto exec = std::make_unique<Executive>(clock, cfg);
    ScriptedTask task(clock, nullptr);
    EXPECT_EQ(exec->run(task), RunEnd::kBadConfig);
    EXPECT_TRUE(task.wakes.empty());
  }
  EXPECT_EQ(Executive::check(ExecutiveConfig{}), nullptr);
}

// --- with the real clock -------------------------------------------------------------------

class CountingTask final : public CycleTask {
 public:
  void run_cycle(std::int64_t now_ns) override {
    last_ns = now_ns;
    cycles.fetch_add(1, std::memory_order_relaxed);
  }
  std::int64_t last_ns = 0;
  std::atomic<std::uint64_t> cycles{0};
};

TEST(Executive, GivenSigtermWhileRunningOnMonotonicClock_ThenRunReturnsStopRequested) {
  saflip::drivers::linux::MonotonicClock clock;
  auto exec = std::make_unique<Executive>(clock, ExecutiveConfig{200.0, 0, 0});
  ASSERT_TRUE(saflip::rt::stop_on_signals(*exec));
  CountingTask task;
  const pthread_t loop_thread = pthread_self();
  std::thread killer([&] {
    while (task.cycles.load(std::memory_order_relaxed) < 5) {
      std::this_thread::yield();
    }
    pthread_kill(loop_thread, SIGTERM);  // to the loop's thread, as a process signal may land
  });
  const RunEnd end = exec->run(task);
  killer.join();
  saflip::rt::reset_stop_signals();
  EXPECT_EQ(end, RunEnd::kStopRequested);
  EXPECT_GE(exec->health().cycles, 5U);
  EXPECT_TRUE(exec->stop_requested());
}

// A task that starts the allocation guard after warm-up and stops it near the end, so the
// measured span covers whole iterations of the loop: sleep, clock reads, histograms, summary.
class GuardedTask final : public CycleTask {
 public:
  explicit GuardedTask(Executive& exec) : exec_(exec) {}
  void run_cycle(std::int64_t /*now_ns*/) override {
    ++cycles_;
    if (cycles_ == kWarmUp) {
      guard_.emplace();
    } else if (cycles_ == kWarmUp + kMeasured) {
      stats = guard_->stop();
      exec_.request_stop();
    }
  }
  static constexpr int kWarmUp = 20;
  static constexpr int kMeasured = 300;  // 0.3 s at 1 kHz, several summary refreshes
  saflip::test::AllocStats stats{};

 private:
  Executive& exec_;
  int cycles_ = 0;
  std::optional<saflip::test::AllocGuard> guard_;
};

TEST(Executive, GivenMonotonicClockAfterStartUp_ThenNoAllocationAndNoPageFaultPerCycle) {
  saflip::drivers::linux::MonotonicClock clock;
  ExecutiveConfig cfg;
  cfg.rate_hz = 1000.0;
  // A refresh inside the warm-up: its code runs once before the guard (a first run may fault the
  // code page in; the firmware's mlockall prefaults code too), then 30 times while guarded.
  cfg.summary_every = 10;
  auto exec = std::make_unique<Executive>(clock, cfg);
  (void)saflip::rt::prefault_stack(std::size_t{256} << 10);
  GuardedTask task(*exec);
  EXPECT_EQ(exec->run(task), RunEnd::kStopRequested);
  EXPECT_EQ(exec->health().cycles, static_cast<std::uint64_t>(GuardedTask::kWarmUp + GuardedTask::kMeasured));
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(task.stats));
}

}  // namespace
