// saflip_bench_executive: the executive's wake-up latency beside cyclictest's (rt-tests), in the
// same run, at the same rate and priority (issue 10, notes/realtime-linux.md). Not Google
// Benchmark: the figure is a latency distribution over a long run, not a throughput.
//
//   saflip_bench_executive [--duration-s 60] [--rate-hz 50] [--priority 80] [--cpu -1]
//                          [--cyclictest cyclictest] [--no-mlock]
//
// cyclictest runs as a child process for the same number of periods (-m -t1 -p P -i period -l N
// -q -h period_us, plus -a CPU when pinned); the executive runs on this process's main thread
// after the same set-up (mlockall, stack prefault, SCHED_FIFO P, affinity) with a MonotonicClock
// and a near-empty task, so what is measured is the loop's pacing. Prints one JSON object:
// p50 / p99 / max wake-up latency in us for both, and overruns (saflip: cycles that ended past
// the next deadline; cyclictest: wake-ups later than one period, its histogram overflow).
// Exit 0 on a complete run, 1 when cyclictest failed or could not be read, 2 on bad flags.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "saflip/linux/monotonic_clock.hpp"
#include "saflip/rt/executive.hpp"
#include "saflip/rt/rt_setup.hpp"

extern char** environ;

namespace {

struct CyclictestFigures {
  bool ok = false;
  std::string error;
  std::uint64_t samples = 0;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
  std::uint64_t overflows = 0;  // later than the histogram (one period)
};

// Percentiles from cyclictest's -h histogram ("BIN COUNT" lines, 1 us bins, then "# Max
// Latencies:" and "# Histogram Overflows:"), with the same rank rule as LatencyHistogram.
CyclictestFigures parse_cyclictest(const std::string& text) {
  CyclictestFigures f;
  std::vector<std::uint64_t> bins;
  std::istringstream in(text);
  std::string line;
  bool have_max = false;
  while (std::getline(in, line)) {
    unsigned long long bin = 0;
    unsigned long long count = 0;
    unsigned long long v = 0;
    if (std::sscanf(line.c_str(), "%llu %llu", &bin, &count) == 2 && line[0] != '#') {
      if (bin >= bins.size()) {
        bins.resize(bin + 1, 0);
      }
      bins[bin] = count;
    } else if (std::sscanf(line.c_str(), "# Max Latencies: %llu", &v) == 1) {
      f.max_us = static_cast<double>(v);
      have_max = true;
    } else if (std::sscanf(line.c_str(), "# Histogram Overflows: %llu", &v) == 1) {
      f.overflows = v;
    }
  }
  std::uint64_t in_bins = 0;
  for (const auto c : bins) {
    in_bins += c;
  }
  f.samples = in_bins + f.overflows;
  if (!have_max || f.samples == 0) {
    f.error = "no histogram in cyclictest's output";
    return f;
  }
  const auto rank = [&](double q) {
    return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(f.samples))));
  };
  const auto quantile = [&](double q) {
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < bins.size(); ++b) {
      seen += bins[b];
      if (seen >= rank(q)) {
        return static_cast<double>(b);
      }
    }
    return f.max_us;  // in the overflow
  };
  f.p50_us = quantile(0.50);
  f.p99_us = quantile(0.99);
  f.ok = true;
  return f;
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
  std::string cyclictest = "cyclictest";
  bool no_mlock = false;
  app.add_option("--duration-s", duration_s, "run length in seconds")->check(CLI::Range(0.1, 86400.0));
  app.add_option("--rate-hz", rate_hz, "loop rate")->check(CLI::Range(1.0, 10000.0));
  app.add_option("--priority", priority, "SCHED_FIFO priority for both (0: SCHED_OTHER)")->check(CLI::Range(0, 99));
  app.add_option("--cpu", cpu, "pin both to this CPU (-1: not pinned)")->check(CLI::Range(-1, 1023));
  app.add_option("--cyclictest", cyclictest, "the cyclictest program (rt-tests)");
  app.add_flag("--no-mlock", no_mlock, "lock memory in neither (sanitizer builds: ASan's shadow cannot be locked)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  const auto period_us = static_cast<long>(std::llround(1e6 / rate_hz));
  const auto cycles = static_cast<std::uint64_t>(std::llround(duration_s * rate_hz));

  // cyclictest first, as a child, so both loops run over the same seconds.
  int out_pipe[2];
  if (pipe(out_pipe) != 0) {
    std::perror("pipe");
    return 1;
  }
  std::vector<std::string> args = {cyclictest,
                                   "-t1",
                                   "-q",
                                   "-i" + std::to_string(period_us),
                                   "-l" + std::to_string(cycles),
                                   "-h" + std::to_string(period_us)};
  if (!no_mlock) {
    args.push_back("-m");
  }
  if (priority > 0) {
    args.push_back("-p" + std::to_string(priority));
  }
  if (cpu >= 0) {
    args.push_back("-a" + std::to_string(cpu));
  }
  std::vector<char*> argv_c;
  for (auto& a : args) {
    argv_c.push_back(a.data());
  }
  argv_c.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, out_pipe[0]);
  pid_t child = -1;
  const int spawn_rc = posix_spawnp(&child, cyclictest.c_str(), &actions, nullptr, argv_c.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out_pipe[1]);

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
  cfg.max_cycles = cycles;
  auto executive = std::make_unique<saflip::rt::Executive>(clock, cfg);
  NearlyEmptyTask task;
  executive->run(task);
  const saflip::rt::ExecutiveHealth& h = executive->health();

  // cyclictest's histogram.
  std::string text;
  std::array<char, 4096> buf{};
  ssize_t n = 0;
  while ((n = read(out_pipe[0], buf.data(), buf.size())) > 0) {
    text.append(buf.data(), static_cast<std::size_t>(n));
  }
  close(out_pipe[0]);
  int status = 0;
  CyclictestFigures ct;
  if (spawn_rc != 0) {
    ct.error = cyclictest + ": cannot start: " + std::strerror(spawn_rc) + " (install rt-tests)";
  } else if (waitpid(child, &status, 0) != child || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    ct.error =
        cyclictest + " failed (exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
  } else {
    ct = parse_cyclictest(text);
  }

  nlohmann::json out;
  out["duration_s"] = duration_s;
  out["rate_hz"] = rate_hz;
  out["priority"] = priority;
  out["cpu"] = cpu;
  out["load_average_1m_at_end"] = load_average_1m();
  out["setup"] = setup;
  out["saflip"] = {{"samples", h.wake_latency.count},
                   {"p50_us", us(h.wake_latency.p50_ns)},
                   {"p99_us", us(h.wake_latency.p99_ns)},
                   {"max_us", us(h.wake_latency.max_ns)},
                   {"overruns", h.overruns},
                   {"late_wakeups", h.late_wakeups},
                   {"skipped_periods", h.skipped_periods},
                   {"cycle_time_p99_us", us(h.cycle_time.p99_ns)},
                   {"checksum", task.checksum() & 0xFF}};
  if (ct.ok) {
    out["cyclictest"] = {{"samples", ct.samples},
                         {"p50_us", ct.p50_us},
                         {"p99_us", ct.p99_us},
                         {"max_us", ct.max_us},
                         {"overruns", ct.overflows}};
    out["p99_difference_us"] = us(h.wake_latency.p99_ns) - ct.p99_us;
  } else {
    out["cyclictest"] = {{"error", ct.error}};
  }
  std::cout << out.dump(2) << "\n";
  return ct.ok ? 0 : 1;
}
