// `saflip sim run [MISSION.yaml]`: the main job (DESIGN 7). Flies the mission (the shipped demo
// when no file is given) in the simulator, writes out/<name>/{metrics.json, report.html,
// image_scores.csv, flight.mcap} and prints a summary table. A progress line on a terminal, quiet otherwise.
// `saflip sim batch SPEC [--seeds N] [--jobs J] [--shard I/N]`: missions x seeds (sim/batch),
// one row per run in <out>/<spec name>/batch.{csv,json} and summary.html; exit 1 when a run fails
// a bar. `saflip sim batch merge TABLE.json... --out DIR` joins shards' tables.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "run_summary.hpp"
#include "saflip/sim/batch/batch.hpp"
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

struct SimBatchOptions {
  std::string spec;
  int seeds = 0;
  int jobs = 1;
  std::string shard = "1/1";
  std::string out_root = "out";
  bool quiet = false;
  std::vector<std::string> merge_inputs;
  std::string merge_out;
};

int batch(const SimBatchOptions& opt) {
  sim::batch::Spec spec;
  std::string error;
  if (!sim::batch::load_spec(opt.spec, spec, error)) {
    std::cerr << "saflip sim batch: " << error << "\n";
    return kExitBadInput;
  }
  sim::batch::Options o;
  o.seeds = opt.seeds;
  o.jobs = opt.jobs;
  o.out_root = opt.out_root;
  o.quiet = opt.quiet;
  if (!sim::batch::parse_shard(opt.shard, o.shard)) {
    std::cerr << "saflip sim batch: --shard: expected I/N with 1 <= I <= N, got '" << opt.shard << "'\n";
    return kExitBadInput;
  }
  nlohmann::json rows;
  if (!sim::batch::run_batch(spec, o, rows, error)) {
    std::cerr << "saflip sim batch: " << error << "\n";
    return kExitBadInput;
  }
  int passed = 0;
  for (const auto& r : rows) {
    passed += r["pass"].get<bool>() ? 1 : 0;
  }
  if (!opt.quiet) {
    std::printf("saflip sim batch: %s: %d of %zu runs pass; %s/%s/{batch.csv, batch.json, summary.html}\n",
                spec.name.c_str(), passed, rows.size(), opt.out_root.c_str(), spec.name.c_str());
  }
  return passed == static_cast<int>(rows.size()) ? 0 : 1;
}

int merge(const SimBatchOptions& opt) {
  std::string error;
  if (!sim::batch::merge_tables(opt.merge_inputs, opt.merge_out, error)) {
    std::cerr << "saflip sim batch merge: " << error << "\n";
    return kExitBadInput;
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
  std::printf("  %-34s %s/{metrics.json, report.html, image_scores.csv, flight.mcap}\n", "files", r.out_dir.c_str());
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

  auto bopt = std::make_shared<SimBatchOptions>();
  auto* batch_cmd = sim_cmd->add_subcommand("batch", "Fly missions x seeds and tabulate every run against the bars");
  batch_cmd->add_option("spec", bopt->spec, "Batch spec (YAML)")->check(CLI::ExistingFile);
  batch_cmd->add_option("--seeds", bopt->seeds, "Seeds per scenario (default: the spec's)")
      ->check(CLI::Range(1, 10'000));
  batch_cmd->add_option("--jobs", bopt->jobs, "Runs in parallel (default 1)")->check(CLI::Range(1, 64));
  batch_cmd->add_option("--shard", bopt->shard, "Run only shard I of N (1-based), e.g. 3/8");
  batch_cmd->add_option("--out", bopt->out_root, "Folder for <out>/<spec name>/ (default: out)");
  batch_cmd->add_flag("--quiet", bopt->quiet, "No per-run lines and no summary line");
  auto* merge_cmd = batch_cmd->add_subcommand("merge", "Join shards' batch.json tables");
  merge_cmd->add_option("tables", bopt->merge_inputs, "batch.json files of the shards")
      ->required()
      ->check(CLI::ExistingFile);
  merge_cmd->add_option("--out", bopt->merge_out, "Folder for the merged tables")->required();
  merge_cmd->callback([bopt, &exit_code] { exit_code = merge(*bopt); });
  batch_cmd->callback([bopt, batch_cmd, &exit_code] {
    if (batch_cmd->got_subcommand("merge")) {
      return;
    }
    if (bopt->spec.empty()) {
      throw CLI::RequiredError("spec");
    }
    exit_code = batch(*bopt);
  });
  add_sim_reconstruct_command(*sim_cmd, exit_code);
  add_sim_serve_command(*sim_cmd, exit_code);
}

}  // namespace saflip::tool
