// `saflip plan` end to end: the real binary on small clouds this test writes, and on bad inputs.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cloud_files.hpp"

namespace saflip {
namespace {

struct CliRun {
  int rc = -1;
  std::string out;
  std::string err;
};

std::string quote(const std::string& s) {
  return "'" + s + "'";
}

CliRun saflip_plan(const test::TempDir& dir, const std::string& args) {
  const std::string err_file = dir.file("stderr.txt");
  const std::string cmd = quote(SAFLIP_CLI) + " plan " + args + " 2>" + quote(err_file);
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) {
    return r;
  }
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) {
    r.out.append(buf, n);
  }
  const int status = pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_file);
  std::stringstream s;
  s << e.rdbuf();
  r.err = s.str();
  return r;
}

nlohmann::json json_of(const CliRun& r) {
  EXPECT_EQ(r.rc, 0) << r.err;
  return nlohmann::json::parse(r.out, nullptr, false);
}

const double kDHov25 = 2.0 * std::tan(69.4 / 2.0 * 3.14159265358979323846 / 180.0) * 25.0 * 0.2;

class PlanCli : public ::testing::Test {
 protected:
  test::TempDir dir;
  std::string wall(const std::string& name, const std::string& bytes) {
    std::string f = dir.file(name);
    test::write_bytes(f, bytes);
    return f;
  }
  // The exact-figure tests check DESIGN 4.1's equations, so they turn saflip's refinements off
  // (face span, distance at the reference, d_hov at the level distance: on by default, they move
  // x_ref by millimetres here).
  std::string paper_params(const std::string& extra_planner_keys = "") {
    const std::string f = dir.file("paper_step.yaml");
    std::ofstream(f) << "version: 1\nplanner: {face_span_m: 0, distance_at_ref: false, hov_at_level_distance: false"
                     << extra_planner_keys << "}\n";
    return " --params " + quote(f);
  }
};

TEST_F(PlanCli, GivenWall25mAheadInEveryFormat_WhenPlanningJson_ThenNearestAndHorizonWithTheIssuesKeys) {
  const auto pts = test::wall_25m_points();
  for (const std::string& f : {wall("a.ply", test::ply_ascii(pts)), wall("b.ply", test::ply_binary(pts, false)),
                               wall("c.ply", test::ply_binary(pts, true)), wall("d.pcd", test::pcd_ascii(pts)),
                               wall("e.pcd", test::pcd_binary(pts))}) {
    const nlohmann::json j =
        json_of(saflip_plan(dir, "--cloud " + quote(f) + " --pose 0,0,0,0 --json" + paper_params()));
    ASSERT_TRUE(j.is_object()) << f;
    EXPECT_EQ(j.size(), 3U);
    EXPECT_EQ(j["status"], "ok") << f;
    ASSERT_EQ(j["nearest"].size(), 3U);
    EXPECT_DOUBLE_EQ(j["nearest"][0].get<double>(), 25.0);
    EXPECT_DOUBLE_EQ(j["nearest"][1].get<double>(), 0.0);
    ASSERT_EQ(j["horizon"].size(), 5U) << f;
    const auto& s0 = j["horizon"][0];
    EXPECT_EQ(s0.size(), 8U);
    for (const char* k : {"x", "y", "z", "yaw_deg", "d", "d_hov", "d_vov", "d_insp"}) {
      EXPECT_TRUE(s0.contains(k)) << k;
    }
    EXPECT_NEAR(s0["x"].get<double>(), 5.0, 1e-9);
    EXPECT_NEAR(s0["y"].get<double>(), kDHov25, 1e-9);
    EXPECT_NEAR(s0["z"].get<double>(), 0.0, 1e-9);
    EXPECT_NEAR(s0["d"].get<double>(), 25.0, 1e-9);
    EXPECT_NEAR(s0["d_insp"].get<double>(), 5.0, 1e-9);
    EXPECT_NEAR(s0["d_hov"].get<double>(), kDHov25, 1e-9);
    EXPECT_NEAR(j["horizon"][1]["d"].get<double>(), 20.0, 0.05);
  }
}

TEST_F(PlanCli, GivenFlags_WhenPlanning_ThenHorizonSignsFilterAndParamsApply) {
  const std::string f = wall("w.ply", test::ply_binary(test::wall_25m_points(), false));
  const auto base = "--cloud " + quote(f) + " --pose=-5,0,0,0 --json ";
  nlohmann::json j =
      json_of(saflip_plan(dir, base + "--horizon 2 --lateral-sign -1 --vertical-sign 1" + paper_params()));
  ASSERT_EQ(j["horizon"].size(), 2U);
  EXPECT_LT(j["horizon"][0]["y"].get<double>(), -1.0);
  EXPECT_GT(j["horizon"][0]["z"].get<double>(), 1.0);
  EXPECT_NEAR(j["horizon"][0]["x"].get<double>(), 5.0, 1e-9);  // 30 m away: d_insp = 10
  j = json_of(saflip_plan(dir, base + "--lateral-sign 0" + paper_params(", d_view_m: 10, horizon: 3")));
  ASSERT_EQ(j["horizon"].size(), 3U);
  EXPECT_NEAR(j["horizon"][0]["x"].get<double>(), 15.0, 1e-9);
  EXPECT_NEAR(j["horizon"][0]["d_insp"].get<double>(), 20.0, 1e-9);
  // Text output has the nearest point and one row per step.
  const CliRun text = saflip_plan(dir, "--cloud " + quote(f) + " --pose 0,0,0,0 --horizon 4");
  EXPECT_EQ(text.rc, 0);
  EXPECT_NE(text.out.find("nearest: 25.000 0.000 0.000"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("yaw_deg"), std::string::npos);
  EXPECT_NE(text.out.find("\n  4 "), std::string::npos) << text.out;
}

TEST_F(PlanCli, GivenBenchFloorBelow_WhenFilterNoneOrCone_ThenFloorOrFace) {
  std::vector<Eigen::Vector3f> pts;
  for (int x = -40; x <= 39; ++x) {
    for (int y = -30; y <= 30; ++y) {
      pts.emplace_back(0.5F * static_cast<float>(x), 0.5F * static_cast<float>(y), 0.0F);  // floor
    }
  }
  for (int y = -30; y <= 30; ++y) {
    for (int z = 0; z <= 60; ++z) {
      pts.emplace_back(20.0F, 0.5F * static_cast<float>(y), 0.5F * static_cast<float>(z));  // face
    }
  }
  const std::string f = wall("bench.pcd", test::pcd_binary(pts));
  nlohmann::json none = json_of(saflip_plan(dir, "--cloud " + quote(f) + " --pose 0,0,10,0 --filter none --json"));
  EXPECT_DOUBLE_EQ(none["nearest"][2].get<double>(), 0.0);
  nlohmann::json cone = json_of(saflip_plan(dir, "--cloud " + quote(f) + " --pose 0,0,10,0 --filter cone --json"));
  EXPECT_DOUBLE_EQ(cone["nearest"][0].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(cone["nearest"][2].get<double>(), 10.0);
  // Facing away with a ground band: nothing left.
  const std::string params = dir.file("band.yaml");
  std::ofstream(params) << "version: 1\nfilter: {ground_band_m: 8}\n";
  nlohmann::json away =
      json_of(saflip_plan(dir, "--cloud " + quote(f) + " --pose 0,0,10,180 --params " + quote(params) + " --json"));
  EXPECT_EQ(away["status"], "no_surface");
  EXPECT_TRUE(away["nearest"].is_null());
  EXPECT_TRUE(away["horizon"].empty());
}

TEST_F(PlanCli, GivenAnEmptyCloud_WhenPlanning_ThenNoSurface) {
  const std::string f = wall("empty.ply", test::ply_ascii({}));
  const nlohmann::json j = json_of(saflip_plan(dir, "--cloud " + quote(f) + " --pose 0,0,0,0 --json"));
  EXPECT_EQ(j["status"], "no_surface");
}

TEST_F(PlanCli, GivenBadInput_WhenPlanning_ThenExitCode2AndAMessageNamingIt) {
  const std::string good = wall("w.ply", test::ply_binary(test::wall_25m_points(), false));
  const std::string bin = test::ply_binary(test::wall_25m_points(), false);
  const std::string truncated = wall("t.ply", bin.substr(0, bin.size() - 5));
  const std::string junk =
      wall("j.pcd", "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 x\n");
  const std::string bad_yaml = dir.file("bad.yaml");
  std::ofstream(bad_yaml) << "version: 1\nplanner: {gamma_h: 1.5}\n";
  struct Case {
    std::string args;
    std::string must_contain;
  };
  const std::vector<Case> cases = {
      {"--cloud " + quote(dir.file("missing.ply")) + " --pose 0,0,0,0", "missing.ply: cannot open"},
      {"--cloud " + quote(truncated) + " --pose 0,0,0,0", "t.ply"},
      {"--cloud " + quote(junk) + " --pose 0,0,0,0", "j.pcd"},
      {"--cloud " + quote(good) + " --pose 0,0,0", "--pose"},
      {"--cloud " + quote(good) + " --pose 0,0,0,north", "--pose"},
      {"--cloud " + quote(good) + " --pose 0,0,0,nan", "--pose"},
      {"--cloud " + quote(good) + " --pose 0,0,0,0 --horizon 0", "--horizon"},
      {"--cloud " + quote(good) + " --pose 0,0,0,0 --horizon 65", "--horizon"},
      {"--cloud " + quote(good) + " --pose 0,0,0,0 --lateral-sign 2", "--lateral-sign"},
      {"--cloud " + quote(good) + " --pose 0,0,0,0 --vertical-sign x", "--vertical-sign"},
      {"--cloud " + quote(good) + " --pose 0,0,0,0 --filter voxel", "--filter"},
      {"--cloud " + quote(good) + " --pose 0,0,0,0 --params " + quote(bad_yaml), "planner.gamma_h"},
      {"--cloud " + quote(good) + " --pose 0,0,0,0 --params " + quote(dir.file("nope.yaml")), "nope.yaml"},
      {"--pose 0,0,0,0", "--cloud"},
  };
  for (const Case& c : cases) {
    const CliRun r = saflip_plan(dir, c.args);
    EXPECT_EQ(r.rc, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.must_contain), std::string::npos) << c.args << "\nstderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
}

}  // namespace
}  // namespace saflip
