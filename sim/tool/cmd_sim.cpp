// `saflip sim run [MISSION.yaml]`: the main job (DESIGN 7). Flies the mission (the shipped demo
// when no file is given) in the simulator, writes out/<name>/{metrics.json, report.html,
// flight.mcap} and prints a summary table. A progress line on a terminal, quiet otherwise.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "commands.hpp"
#include "run_summary.hpp"
#include "saflip/sim/run/sim_runner.hpp"

namespace saflip::tool {
namespace {

struct SimRunOptions {
  std::string mission;
  std::string out_root = "out";
  bool quiet = false;
  bool images = false;
};

int run(const SimRunOptions& opt) {
  sim::SimMission mission;
  std::string error;
  const bool ok = opt.mission.empty()
                      ? sim::parse_sim_mission(sim::demo_mission_yaml(), "(built-in demo mission)", "", mission, error)
                      : sim::load_sim_mission(opt.mission, mission, error);
  if (!ok) {
    std::cerr << "saflip sim run: " << error << "\n";
    return kExitBadInput;
  }
  sim::RunOptions ro;
  ro.out_root = opt.out_root;
  ro.images = opt.images;
  const bool tty = isatty(STDERR_FILENO) == 1 && !opt.quiet;
  if (tty) {
    ro.progress = [](double t_s, core::MissionState s, std::uint32_t landmark, std::uint32_t total) {
      std::fprintf(stderr, "\r  t = %6.1f s  %-8s  landmark %u/%u ", t_s, core::to_string(s),
                   std::min(landmark + 1, total), total);
      std::fflush(stderr);
    };
  }
  sim::RunResult result;
  if (!sim::run_mission(mission, ro, result, error)) {
    if (tty) {
      std::fprintf(stderr, "\n");
    }
    std::cerr << "saflip sim run: " << error << "\n";
    return kExitBadInput;
  }
  if (tty) {
    std::fprintf(stderr, "\n");
  }
  if (!opt.quiet) {
    print_run_summary("saflip sim run", mission, result);
  }
  return 0;
}

}  // namespace

namespace {

std::string fmt(double v, int decimals = 3) {
  if (!std::isfinite(v)) {
    return "-";
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

void print_run_summary(const char* command, const sim::SimMission& m, const sim::RunResult& r) {
  const sim::MissionMetrics& x = r.metrics;
  std::printf("\n%s: %s (%s)\n", command, m.name.c_str(), m.source.c_str());
  std::printf("  %-34s %s\n", "final state", x.final_state.c_str());
  std::printf("  %-34s %d / %d\n", "landmarks reached in order", x.landmarks_reached, x.landmarks_total);
  std::printf("  %-34s %s\n", "returned home", x.returned_home ? "yes" : "no");
  std::printf("  %-34s %zu\n", "captures", x.captures);
  std::printf("  %-34s mean %s  p95 %s  max %s\n", "viewing distance error (m)",
              fmt(x.viewing_distance_error_m.mean).c_str(), fmt(x.viewing_distance_error_m.p95).c_str(),
              fmt(x.viewing_distance_error_m.max).c_str());
  std::printf("  %-34s median %s  p5 %s\n", "forward overlap", fmt(x.forward_overlap.median).c_str(),
              fmt(x.forward_overlap.p5).c_str());
  std::printf("  %-34s median %s  p5 %s\n", "side overlap", fmt(x.side_overlap.median).c_str(),
              fmt(x.side_overlap.p5).c_str());
  std::printf("  %-34s %s\n", "coverage of the region of interest", fmt(x.coverage).c_str());
  std::printf("  %-34s %s\n", "min clearance (m)", fmt(x.min_clearance_m).c_str());
  std::printf("  %-34s %s s, %s m\n", "duration, path length", fmt(x.duration_s, 1).c_str(),
              fmt(x.path_length_m, 1).c_str());
  std::printf("  %-34s median %s  p99 %s\n", "planner cycle (us)", fmt(x.planner_cycle_us.median, 1).c_str(),
              fmt(x.planner_cycle_us.p99, 1).c_str());
  std::printf("  %-34s %sx real time (%s s wall)\n", "simulation speed", fmt(x.sim_speedup, 1).c_str(),
              fmt(r.wall_s, 2).c_str());
  std::printf("  %-34s %s/{metrics.json, report.html, flight.mcap}\n", "files", r.out_dir.c_str());
}

void add_sim_command(CLI::App& app, int& exit_code) {
  auto* sim_cmd = app.add_subcommand("sim", "Simulated missions");
  sim_cmd->require_subcommand(1);
  auto opt = std::make_shared<SimRunOptions>();
  auto* run_cmd = sim_cmd->add_subcommand("run", "Fly a mission in the simulator (the demo mission by default)");
  run_cmd->add_option("mission", opt->mission, "Mission file (YAML); omit for the built-in demo")
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--out", opt->out_root, "Folder for out/<mission>/ results (default: out)");
  run_cmd->add_flag("--quiet", opt->quiet, "No progress line and no summary table");
  run_cmd->add_flag(
      "--images", opt->images,
      "Render the camera's image at every capture (images/, colmap/, truth/) for `saflip sim reconstruct`");
  run_cmd->callback([opt, &exit_code] { exit_code = run(*opt); });
  add_sim_reconstruct_command(*sim_cmd, exit_code);
  add_sim_serve_command(*sim_cmd, exit_code);
}

}  // namespace saflip::tool
