// `saflip sim reconstruct out/<mission>`: COLMAP on the captures `saflip sim run --images`
// rendered, scored against the true surface (sim/reconstruct). Prints each stage as it runs (the
// stages take minutes on two cores) and resumes a stopped run from its finished stages.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "saflip/sim/reconstruct/reconstruct.hpp"

namespace saflip::tool {
namespace {

struct ReconstructCli {
  std::string dir;
  std::string matcher = "auto";
  std::string colmap = "colmap";
  int threads = -1;
  bool restart = false;
};

int run(const ReconstructCli& cli) {
  sim::ReconstructOptions o;
  o.colmap = cli.colmap;
  o.threads = cli.threads;
  o.restart = cli.restart;
  o.matcher = cli.matcher == "exhaustive"   ? sim::MatcherKind::kExhaustive
              : cli.matcher == "sequential" ? sim::MatcherKind::kSequential
                                            : sim::MatcherKind::kAuto;
  o.progress = [](const std::string& line) {
    std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
  };
  std::fprintf(stderr, "saflip sim reconstruct: %s\n", cli.dir.c_str());
  sim::ReconstructSummary s;
  std::string error;
  const sim::ReconstructStatus status = sim::reconstruct(cli.dir, o, s, error);
  if (status != sim::ReconstructStatus::kOk) {
    std::cerr << "saflip sim reconstruct: " << error << "\n";
    return status == sim::ReconstructStatus::kBadInput ? kExitBadInput : 1;
  }
  std::printf("\nsaflip sim reconstruct: %s\n", cli.dir.c_str());
  std::printf("  %-44s %zu / %zu\n", "registered, blind (no pose prior)", s.registered_blind, s.images);
  std::printf("  %-44s %.3f / %.3f\n", "blind camera error after alignment, mean / max m",
              s.blind_position_error_mean_m, s.blind_position_error_max_m);
  std::printf("  %-44s %zu\n", "posed cloud points", s.posed_points);
  std::printf("  %-44s %.3f / %.3f / %.3f\n", "cloud-to-mesh mean / median / p95 m", s.c2m_mean_m, s.c2m_median_m,
              s.c2m_p95_m);
  std::printf("  %-44s %.3f\n", "region of interest within 0.5 m", s.roi_coverage_0p5m);
  std::printf("  %-44s %s/reconstruction/{reconstruction.json, posed.ply, blind.ply}\n", "files", cli.dir.c_str());
  return 0;
}

}  // namespace

void add_sim_reconstruct_command(CLI::App& sim_cmd, int& exit_code) {
  auto cli = std::make_shared<ReconstructCli>();
  auto* cmd = sim_cmd.add_subcommand("reconstruct", "Run COLMAP on a mission's rendered captures and score the model");
  cmd->add_option("dir", cli->dir, "A mission's output folder, out/<mission> (after saflip sim run --images)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--matcher", cli->matcher, "auto (exhaustive up to 60 images), exhaustive or sequential")
      ->check(CLI::IsMember({"auto", "exhaustive", "sequential"}));
  cmd->add_option("--colmap", cli->colmap, "The COLMAP program (default: colmap on PATH)");
  cmd->add_option("--threads", cli->threads, "COLMAP threads (-1: every core)")->check(CLI::Range(-1, 256));
  cmd->add_flag("--restart", cli->restart, "Run every stage again instead of resuming");
  cmd->callback([cli, &exit_code] { exit_code = run(*cli); });
}

}  // namespace saflip::tool
