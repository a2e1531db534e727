#pragma once
// `saflip sim batch` (DESIGN 7, issue 14 section 5): missions x seeds flown with the existing run
// API (sim::run_mission), one table row per run with every metric and the bar verdict.
//
// A batch spec (YAML):
//
//   version: 1
//   name: family                        # output folder <out>/<name>/; letters, digits, '-', '_'
//   seeds: 10                           # per scenario (--seeds overrides)
//   scenarios:
//     - name: pit_h8_a55                # letters, digits, '-', '_'
//       description: "8 m benches, 55 deg faces"
//       mission: ../missions/demo_pit.yaml      # relative to the spec file
//       set: {world: {pit_wall: {bench_height_m: 8, face_angle_deg: 55}}}   # deep-merged over it
//
// Run k of a scenario (seed s = k + 1) sets the wind and pose-estimate noise seed
// (vehicle.seed), the LiDAR noise and sampling seed (sim.seed) and, for a pit wall, the roughness
// seed and the recession's centre (shifted by a seeded draw within a quarter of its half width).
// `--shard I/N` keeps the runs whose index (scenario-major, then seed) is I modulo N, so a cluster
// job array spreads one batch; `merge` joins the shards' tables.
//
// Host code: allocates; run_batch uses `jobs` worker threads, each flying whole runs.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "saflip/sim/run/sim_mission.hpp"
#include "saflip/sim/scoring/metrics.hpp"

namespace saflip::sim::batch {

struct Scenario {
  std::string name;
  std::string description;
  std::string yaml;      // the mission document with `set` merged in
  std::string base_dir;  // the mission file's folder (relative mesh paths)
  std::string source;    // "spec.yaml: scenarios[2] (mission.yaml)" for messages
};

struct Spec {
  std::string name;
  int seeds = 10;
  std::vector<Scenario> scenarios;
};

/// Reads a batch spec and every mission it names (each parsed once as a check). False with a
/// message naming the file, the key and what was expected.
bool load_spec(const std::string& path, Spec& out, std::string& error);

struct Shard {
  int index = 0;  // 0-based
  int count = 1;
};
/// Parses "I/N" (1 <= I <= N, shard I of N; stored 0-based). False on anything else.
bool parse_shard(const std::string& text, Shard& out);

struct Options {
  int seeds = 0;  // 0: the spec's
  int jobs = 1;
  Shard shard{};
  std::string out_root = "out";  // rows and reports go to <out_root>/<spec name>/
  bool quiet = false;
};

/// One run's mission: the scenario with seed `seed` applied (name "<scenario>-s<seed>").
bool make_run_mission(const Scenario& s, int seed, SimMission& out, std::string& error);

/// The bars of issue 14 on one run's metrics; empty when every bar is met. Side overlap is judged
/// only where the mission has more than one sweep (a metric with samples).
std::vector<std::string> bar_failures(const MissionMetrics& m, const SimMission& mission);

/// Flies this shard's runs and writes batch.json, batch.csv and summary.html under
/// <out_root>/<spec name>/ (reports of the runs beside them). False with `error` when a file
/// cannot be written; a run that fails to start is a row with its error (and fails the bar).
bool run_batch(const Spec& spec, const Options& options, nlohmann::json& rows, std::string& error);

/// Writes the three tables for `rows` into `dir`.
bool write_tables(const std::string& dir, const std::string& name, const nlohmann::json& rows, std::string& error);

/// Joins shard tables (batch.json files) into `out_dir`'s tables. Rows are sorted by scenario and
/// seed; a run present twice is an error.
bool merge_tables(const std::vector<std::string>& inputs, const std::string& out_dir, std::string& error);

}  // namespace saflip::sim::batch
