// `saflip sim batch` (issue 14 section 5): the spec loader and its refusals, the seeds a run
// gets, shards, and a real two-run batch (the short wall_gap mission) split into two shards and
// merged into one table.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "saflip/sim/batch/batch.hpp"

namespace {

namespace batch = saflip::sim::batch;
namespace fs = std::filesystem;

const std::string kSource = SAFLIP_SOURCE_DIR;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / "saflip_sim_batch" / name;
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string write_spec(const fs::path& dir, const std::string& text) {
  const fs::path p = dir / "spec.yaml";
  std::ofstream(p) << text;
  return p.string();
}

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(SimBatch, GivenTheShippedFamily_WhenLoading_ThenEveryScenarioParsesWithADescription) {
  batch::Spec spec;
  std::string error;
  ASSERT_TRUE(batch::load_spec(kSource + "/sim/batch/family.yaml", spec, error)) << error;
  EXPECT_EQ(spec.name, "family");
  EXPECT_EQ(spec.seeds, 10);
  EXPECT_GE(spec.scenarios.size(), 11U);
  for (const batch::Scenario& s : spec.scenarios) {
    EXPECT_FALSE(s.description.empty()) << s.name;
  }
}

TEST(SimBatch, GivenBadSpecs_WhenLoading_ThenTheMessageNamesFileAndKey) {
  const fs::path dir = scratch("bad");
  const std::string mission = kSource + "/sim/missions/wall_gap.yaml";
  struct Case {
    std::string text;
    std::string key;
  };
  const Case cases[] = {
      {"version: 1\nname: b\nscenarios: []\n", "'scenarios'"},
      {"version: 2\nname: b\n", "'version'"},
      {"version: 1\nname: 'a b'\nscenarios: [{name: x, mission: " + mission + "}]\n", "'name'"},
      {"version: 1\nname: b\nseeds: 0\nscenarios: [{name: x, mission: " + mission + "}]\n", "'seeds'"},
      {"version: 1\nname: b\nscenarios: [{name: x, mision: " + mission + "}]\n", "'scenarios[0].mision'"},
      {"version: 1\nname: b\nscenarios: [{name: x, mission: nowhere.yaml}]\n", "'scenarios[0].mission'"},
      {"version: 1\nname: b\nscenarios: [{name: x, mission: " + mission + "}, {name: x, mission: " + mission + "}]\n",
       "'scenarios[1].name'"},
      // A `set` that breaks the mission: the mission loader's message, naming the scenario.
      {"version: 1\nname: b\nscenarios: [{name: x, mission: " + mission + ", set: {planner: {gamma_h: 2}}}]\n",
       "gamma_h"},
      {"version: 1\nname: b\nscenarios: [{name: x, mission: [1\n", "spec.yaml"},
  };
  for (const Case& c : cases) {
    batch::Spec spec;
    std::string error;
    EXPECT_FALSE(batch::load_spec(write_spec(dir, c.text), spec, error)) << c.text;
    EXPECT_NE(error.find("spec.yaml"), std::string::npos) << error;
    EXPECT_NE(error.find(c.key), std::string::npos) << c.key << " not in: " << error;
  }
}

TEST(SimBatch, GivenShardTexts_WhenParsing_ThenOnlyIOfNWith1LeIleNIsAccepted) {
  batch::Shard s;
  EXPECT_TRUE(batch::parse_shard("3/8", s));
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 8);
  for (const char* bad : {"0/8", "9/8", "1/0", "a/2", "1-2", "/2", "2/", "", "1/2/3", "-1/2"}) {
    EXPECT_FALSE(batch::parse_shard(bad, s)) << bad;
  }
}

TEST(SimBatch, GivenTwoSeeds_WhenMakingRuns_ThenEachHasItsOwnNameAndSeeds) {
  batch::Spec spec;
  std::string error;
  ASSERT_TRUE(batch::load_spec(kSource + "/sim/batch/family.yaml", spec, error)) << error;
  saflip::sim::SimMission a;
  saflip::sim::SimMission b;
  ASSERT_TRUE(batch::make_run_mission(spec.scenarios[0], 1, a, error)) << error;
  ASSERT_TRUE(batch::make_run_mission(spec.scenarios[0], 2, b, error)) << error;
  EXPECT_EQ(a.name, spec.scenarios[0].name + "-s1");
  EXPECT_EQ(b.name, spec.scenarios[0].name + "-s2");
  EXPECT_NE(a.vehicle.wind.seed, b.vehicle.wind.seed);
  EXPECT_NE(a.vehicle.noise.seed, b.vehicle.noise.seed);
  EXPECT_NE(a.sim.seed, b.sim.seed);
  EXPECT_NE(a.world.pit_wall.seed, b.world.pit_wall.seed);
  // The scenario's `set` arrived: 8 m benches, 55 deg.
  EXPECT_DOUBLE_EQ(a.world.pit_wall.bench_height_m, 8.0);
  EXPECT_DOUBLE_EQ(a.world.pit_wall.face_angle_deg, 55.0);
}

TEST(SimBatch, GivenTwoShardsOfAShortBatch_WhenRunAndMerged_ThenOneRowPerRunWithEveryMetricAndTheVerdict) {
  const fs::path dir = scratch("run");
  const std::string spec_path =
      write_spec(dir,
                 "version: 1\nname: gap\nseeds: 2\nscenarios:\n  - name: gap\n    description: the shipped wall_gap\n"
                 "    mission: " +
                     kSource + "/sim/missions/wall_gap.yaml\n");
  batch::Spec spec;
  std::string error;
  ASSERT_TRUE(batch::load_spec(spec_path, spec, error)) << error;
  std::vector<std::string> tables;
  for (int i = 0; i < 2; ++i) {
    batch::Options o;
    o.shard = batch::Shard{i, 2};
    o.out_root = (dir / ("shard" + std::to_string(i))).string();
    o.quiet = true;
    nlohmann::json rows;
    ASSERT_TRUE(batch::run_batch(spec, o, rows, error)) << error;
    ASSERT_EQ(rows.size(), 1U);
    EXPECT_EQ(rows[0]["seed"], i + 1);
    // wall_gap holds and returns by design: it never inspects, so it fails the bars, and says why.
    EXPECT_FALSE(rows[0]["pass"].get<bool>());
    EXPECT_FALSE(rows[0]["failures"].empty());
    EXPECT_TRUE(rows[0]["metrics"].contains("coverage"));
    EXPECT_TRUE(fs::exists(fs::path(o.out_root) / "gap" / rows[0]["report"].get<std::string>()));
    tables.push_back((fs::path(o.out_root) / "gap" / "batch.json").string());
  }
  ASSERT_TRUE(batch::merge_tables(tables, (dir / "merged").string(), error)) << error;
  const nlohmann::json merged = nlohmann::json::parse(read(dir / "merged" / "batch.json"));
  ASSERT_EQ(merged["rows"].size(), 2U);
  EXPECT_EQ(merged["rows"][0]["seed"], 1);
  EXPECT_EQ(merged["rows"][1]["seed"], 2);
  EXPECT_TRUE(fs::exists(dir / "merged" / merged["rows"][1]["report"].get<std::string>()));
  const std::string csv = read(dir / "merged" / "batch.csv");
  EXPECT_EQ(csv.rfind("scenario,description,seed,pass,failures,", 0), 0U) << csv.substr(0, 200);
  EXPECT_NE(csv.find("metrics.viewing_distance_error_m.p95"), std::string::npos);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  const std::string html = read(dir / "merged" / "summary.html");
  EXPECT_NE(html.find("0 of 2 runs pass"), std::string::npos);
  // The same table twice is refused: a run in two shards.
  EXPECT_FALSE(batch::merge_tables({tables[0], tables[0]}, (dir / "twice").string(), error));
  EXPECT_NE(error.find("more than one input"), std::string::npos) << error;
}

}  // namespace
