// saflip_bench_executive: the executive's wake-up latency beside cyclictest's (rt-tests), in the
// same run, at the same rate and priority (issue 10, notes/realtime-linux.md). Not Google
// Benchmark: the figure is a latency distribution over a long run, not a throughput.
//
//   saflip_bench_executive [--duration-s 60] [--rate-hz 50] [--priority 80] [--cpu -1]
//                          [--blocks 30 | --concurrent] [--cyclictest cyclictest] [--no-mlock]
//
// The run alternates the two in short blocks (default 30, 2 s each in a 60 s run): cyclictest as a
// child process (-m -t1 -p P -i period -l N -q -h period_us, plus -a CPU when pinned), then the
// executive on this process's main thread after the same set-up as the firmware's main (mlockall,
// stack prefault, SCHED_FIFO P, affinity) with a MonotonicClock and a near-empty task, so what is
// measured is the loop's pacing. Alternating, both see the same minutes of the machine's noise
// without disturbing each other; a VM's noise comes in bursts of seconds, so blocks of 10 s left
// one side 120 us behind in one run and 2 s blocks share the bursts. Run together instead, they
// measure their contention, not the loop: on a 2-vCPU VM two cyclictests at once reach p99 1.2-1.4
// ms where one alone has 0.17 ms (`--concurrent` still runs them so, for comparison). Prints one
// JSON object: p50 / p99 / max wake-up latency in us for both over all blocks, and overruns
// (saflip: cycles that ended past the next deadline; cyclictest: wake-ups later than one period,
// its histogram overflow).
// Exit 0 on a complete run, 1 when cyclictest failed or could not be read, 2 on bad flags.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "saflip/linux/monotonic_clock.hpp"
#include "saflip/rt/executive.hpp"
#include "saflip/rt/rt_setup.hpp"

extern char** environ;

namespace {

// cyclictest's -h histogram ("BIN COUNT" lines, 1 us bins, then "# Max Latencies:" and
// "# Histogram Overflows:"), summed over the blocks of a run.
struct CyclictestHistogram {
  std::vector<std::uint64_t> bins;
  std::uint64_t overflows = 0;  // later than the histogram (one period)
  double max_us = 0.0;
  std::uint64_t runs = 0;
};

// Adds one cyclictest run's output; false when it holds no histogram.
bool add_cyclictest_output(const std::string& text, CyclictestHistogram& h) {
  std::istringstream in(text);
  std::string line;
  bool have_max = false;
  while (std::getline(in, line)) {
    unsigned long long bin = 0;
    unsigned long long count = 0;
    unsigned long long v = 0;
    if (std::sscanf(line.c_str(), "%llu %llu", &bin, &count) == 2 && line[0] != '#') {
      if (bin >= h.bins.size()) {
        h.bins.resize(bin + 1, 0);
      }
      h.bins[bin] += count;
    } else if (std::sscanf(line.c_str(), "# Max Latencies: %llu", &v) == 1) {
      h.max_us = std::max(h.max_us, static_cast<double>(v));
      have_max = true;
    } else if (std::sscanf(line.c_str(), "# Histogram Overflows: %llu", &v) == 1) {
      h.overflows += v;
    }
  }
  h.runs += have_max ? 1 : 0;
  return have_max;
}

struct CyclictestFigures {
  std::uint64_t samples = 0;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
  std::uint64_t overflows = 0;
};

// Percentiles with the same rank rule as LatencyHistogram.
CyclictestFigures figures_of(const CyclictestHistogram& h) {
  CyclictestFigures f;
  std::uint64_t in_bins = 0;
  for (const auto c : h.bins) {
    in_bins += c;
  }
  f.samples = in_bins + h.overflows;
  f.max_us = h.max_us;
  f.overflows = h.overflows;
  if (f.samples == 0) {
    return f;
  }
  const auto rank = [&](double q) {
    return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(f.samples))));
  };
  const auto quantile = [&](double q) {
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < h.bins.size(); ++b) {
      seen += h.bins[b];
      if (seen >= rank(q)) {
        return static_cast<double>(b);
      }
    }
    return f.max_us;  // in the overflow
  };
  f.p50_us = quantile(0.50);
  f.p99_us = quantile(0.99);
  return f;
}

// Runs cyclictest to the end and returns its standard output; empty `error` on success.
std::string run_cyclictest(const std::vector<std::string>& args, std::string& error) {
  int out_pipe[2];
  if (pipe(out_pipe) != 0) {
    error = std::string("pipe: ") + std::strerror(errno);
    return {};
  }
  std::vector<std::string> mutable_args = args;
  std::vector<char*> argv_c;
  for (auto& a : mutable_args) {
    argv_c.push_back(a.data());
  }
  argv_c.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, out_pipe[0]);
  pid_t child = -1;
  const int spawn_rc = posix_spawnp(&child, args[0].c_str(), &actions, nullptr, argv_c.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out_pipe[1]);
  std::string text;
  std::array<char, 4096> buf{};
  ssize_t n = 0;
  while ((n = read(out_pipe[0], buf.data(), buf.size())) > 0) {
    text.append(buf.data(), static_cast<std::size_t>(n));
  }
  close(out_pipe[0]);
  if (spawn_rc != 0) {
    error = args[0] + ": cannot start: " + std::strerror(spawn_rc) + " (install rt-tests)";
    return {};
  }
  int status = 0;
  if (waitpid(child, &status, 0) != child || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    error = args[0] + " failed (exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
    return {};
  }
  return text;
}

class NearlyEmptyTask final : public saflip::rt::CycleTask {
 public:
  void run_cycle(std::int64_t now_ns) override {
    // A few cache lines of work, so the cycle is not optimised away.
    for (auto& v : scratch_) {
      v = v * 31 + static_cast<std::uint64_t>(now_ns);
    }
  }
  [[nodiscard]] std::uint64_t checksum() const { return scratch_[0]; }

 private:
  std::array<std::uint64_t, 64> scratch_{};
};

double us(std::int64_t ns) {
  return static_cast<double>(ns) * 1e-3;
}

double load_average_1m() {
  std::ifstream f("/proc/loadavg");
  double l = -1.0;
  f >> l;
  return l;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The executive's wake-up latency beside cyclictest's, as JSON"};
  double duration_s = 60.0;
  double rate_hz = 50.0;
  int priority = 80;
  int cpu = -1;
  int blocks = 30;
  bool concurrent = false;
  std::string cyclictest = "cyclictest";
  bool no_mlock = false;
  app.add_option("--duration-s", duration_s, "run length in seconds, for each of the two")
      ->check(CLI::Range(0.1, 86400.0));
  app.add_option("--rate-hz", rate_hz, "loop rate")->check(CLI::Range(1.0, 10000.0));
  app.add_option("--priority", priority, "SCHED_FIFO priority for both (0: SCHED_OTHER)")->check(CLI::Range(0, 99));
  app.add_option("--cpu", cpu, "pin both to this CPU (-1: not pinned)")->check(CLI::Range(-1, 1023));
  app.add_option("--blocks", blocks, "alternate the two in this many blocks each")->check(CLI::Range(1, 1000));
  app.add_flag("--concurrent", concurrent, "run both at once instead, over the same seconds (they then compete)");
  app.add_option("--cyclictest", cyclictest, "the cyclictest program (rt-tests)");
  app.add_flag("--no-mlock", no_mlock, "lock memory in neither (sanitizer builds: ASan's shadow cannot be locked)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (concurrent) {
    blocks = 1;
  }

  const auto period_us = static_cast<long>(std::llround(1e6 / rate_hz));
  const auto cycles = static_cast<std::uint64_t>(std::llround(duration_s * rate_hz));
  // Every period in one block or another: the first cycles % blocks blocks take one more.
  blocks =
      static_cast<int>(std::min<std::uint64_t>(static_cast<std::uint64_t>(blocks), std::max<std::uint64_t>(1, cycles)));
  const auto block_cycles = [&](int b) {
    const auto n = static_cast<std::uint64_t>(blocks);
    return cycles / n + (static_cast<std::uint64_t>(b) < cycles % n ? 1 : 0);
  };
  std::vector<std::string> args = {
      cyclictest, "-t1", "-q", "-i" + std::to_string(period_us), "-l", "-h" + std::to_string(period_us)};
  if (!no_mlock) {
    args.push_back("-m");
  }
  if (priority > 0) {
    args.push_back("-p" + std::to_string(priority));
  }
  if (cpu >= 0) {
    args.push_back("-a" + std::to_string(cpu));
  }

  // The executive, on this thread, after the same set-up as the firmware's main.
  saflip::rt::RtOptions rt;
  rt.lock_memory = !no_mlock;
  rt.fifo_priority = priority;
  rt.cpu = cpu;
  nlohmann::json setup = nlohmann::json::array();
  for (const auto& step : saflip::rt::apply_rt_options(rt)) {
    setup.push_back({{"step", step.name}, {"applied", step.applied}, {"message", step.message}});
  }
  saflip::drivers::linux::MonotonicClock clock;
  saflip::rt::ExecutiveConfig cfg;
  cfg.rate_hz = rate_hz;

  auto wake_latency = std::make_unique<saflip::rt::LatencyHistogram>();
  auto cycle_time = std::make_unique<saflip::rt::LatencyHistogram>();
  saflip::rt::ExecutiveHealth sum{};
  NearlyEmptyTask task;
  const auto run_executive = [&](int b) {
    cfg.max_cycles = block_cycles(b);
    auto executive = std::make_unique<saflip::rt::Executive>(clock, cfg);
    executive->run(task);
    wake_latency->merge(executive->wake_latency());
    cycle_time->merge(executive->cycle_time());
    sum.overruns += executive->health().overruns;
    sum.late_wakeups += executive->health().late_wakeups;
    sum.skipped_periods += executive->health().skipped_periods;
  };

  CyclictestHistogram ct_hist;
  std::string ct_error;
  for (int b = 0; b < blocks && ct_error.empty(); ++b) {
    args[4] = "-l" + std::to_string(block_cycles(b));
    std::string text;
    if (concurrent) {
      std::thread reader([&] { text = run_cyclictest(args, ct_error); });
      run_executive(b);
      reader.join();
    } else {
      // Alternating, so both see the same minutes of the machine but never compete for its CPUs.
      text = run_cyclictest(args, ct_error);
      run_executive(b);
    }
    if (ct_error.empty() && !add_cyclictest_output(text, ct_hist)) {
      ct_error = "no histogram in cyclictest's output";
    }
  }

  const saflip::rt::LatencySummary wl = wake_latency->summary();
  nlohmann::json out;
  out["duration_s"] = duration_s;
  out["rate_hz"] = rate_hz;
  out["priority"] = priority;
  out["cpu"] = cpu;
  out["mode"] = concurrent ? "concurrent" : "alternating blocks";
  out["blocks"] = blocks;
  out["load_average_1m_at_end"] = load_average_1m();
  out["setup"] = setup;
  out["saflip"] = {{"samples", wl.count},
                   {"p50_us", us(wl.p50_ns)},
                   {"p99_us", us(wl.p99_ns)},
                   {"max_us", us(wl.max_ns)},
                   {"overruns", sum.overruns},
                   {"late_wakeups", sum.late_wakeups},
                   {"skipped_periods", sum.skipped_periods},
                   {"cycle_time_p99_us", us(cycle_time->quantile_ns(0.99))},
                   {"checksum", task.checksum() & 0xFF}};
  if (ct_error.empty()) {
    const CyclictestFigures ct = figures_of(ct_hist);
    out["cyclictest"] = {{"samples", ct.samples},
                         {"p50_us", ct.p50_us},
                         {"p99_us", ct.p99_us},
                         {"max_us", ct.max_us},
                         {"overruns", ct.overflows}};
    out["p99_difference_us"] = us(wl.p99_ns) - ct.p99_us;
  } else {
    out["cyclictest"] = {{"error", ct_error}};
  }
  std::cout << out.dump(2) << "\n";
  return ct_error.empty() ? 0 : 1;
}
