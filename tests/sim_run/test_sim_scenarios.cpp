// Issue 6's bar, flown: every shipped scenario through the simulated devices, the firmware's
// decoders and its flight cycle, scored from ground truth (DESIGN 7.1).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "saflip/sim/run/sim_runner.hpp"

namespace {

using saflip::core::EventReason;
using saflip::core::MissionState;

saflip::sim::SimMission load(const std::string& file) {
  saflip::sim::SimMission m;
  std::string error;
  EXPECT_TRUE(saflip::sim::load_sim_mission(std::string(SAFLIP_SOURCE_DIR) + "/sim/missions/" + file, m, error))
      << error;
  return m;
}

saflip::sim::RunResult fly(const saflip::sim::SimMission& m) {
  saflip::sim::RunOptions o;
  o.out_root = (std::filesystem::temp_directory_path() / "saflip_sim_scenarios").string();
  saflip::sim::RunResult r;
  std::string error;
  EXPECT_TRUE(saflip::sim::run_mission(m, o, r, error)) << error;
  return r;
}

// The inspection bar of issue 6 for a mission that must complete.
void expect_inspection_bar(const saflip::sim::SimMission& m, const saflip::sim::RunResult& r) {
  const saflip::sim::MissionMetrics& x = r.metrics;
  const double gamma_h = m.mission.params.view.gamma_h;
  EXPECT_EQ(r.final_state, MissionState::kDone);
  EXPECT_EQ(x.landmarks_reached, x.landmarks_total);
  EXPECT_TRUE(x.returned_home);
  EXPECT_GT(x.captures, 5U);
  EXPECT_LE(x.viewing_distance_error_m.mean, 0.5);
  EXPECT_LE(x.viewing_distance_error_m.p95, 1.5);
  EXPECT_NEAR(x.forward_overlap.median, gamma_h, 0.05);
  EXPECT_GE(x.forward_overlap.p5, gamma_h - 0.15);
  EXPECT_GE(x.coverage, 0.9);
  EXPECT_GE(x.min_clearance_m, m.mission.params.safety.clearance_min_m);
  for (const char* f : {"metrics.json", "report.html", "image_scores.csv", "flight.mcap"}) {
    EXPECT_TRUE(std::filesystem::exists(r.out_dir + "/" + f)) << f;
  }
  // image_scores.csv: a header and one row per image.
  std::ifstream csv(r.out_dir + "/image_scores.csv");
  std::string line;
  std::size_t rows = 0;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line.rfind("index,t_s,x_m,y_m,z_m,yaw_deg,sweep,d_true_m", 0), 0U) << line;
  while (std::getline(csv, line)) {
    ++rows;
  }
  EXPECT_EQ(rows, x.captures);
}

TEST(SimScenarios, GivenPlaneWall_WhenFlown_ThenInspectionBarMet) {
  const auto m = load("plane_wall.yaml");
  expect_inspection_bar(m, fly(m));
}

// The same wall with its route drawn in QGroundControl (issue 14, section 7): its waypoints are
// within a millimetre of plane_wall's, so it flies the same mission - the same captures and
// landmarks, the same path to a millimetre.
TEST(SimScenarios, GivenPlaneWallDrawnInQgc_WhenFlown_ThenTheSameFlightAsPlaneWall) {
  const auto r_enu = fly(load("plane_wall.yaml"));
  const auto m = load("plane_wall_qgc.yaml");
  const auto r_qgc = fly(m);
  expect_inspection_bar(m, r_qgc);
  EXPECT_EQ(r_qgc.metrics.captures, r_enu.metrics.captures);
  EXPECT_EQ(r_qgc.metrics.landmarks_reached, r_enu.metrics.landmarks_reached);
  EXPECT_EQ(r_qgc.metrics.final_state, r_enu.metrics.final_state);
  EXPECT_NEAR(r_qgc.metrics.duration_s, r_enu.metrics.duration_s, 0.05);
  EXPECT_NEAR(r_qgc.metrics.path_length_m, r_enu.metrics.path_length_m, 1e-3);
  EXPECT_NEAR(r_qgc.metrics.coverage, r_enu.metrics.coverage, 1e-3);
  EXPECT_NEAR(r_qgc.metrics.viewing_distance_error_m.mean, r_enu.metrics.viewing_distance_error_m.mean, 1e-3);
}

TEST(SimScenarios, GivenExternalBuildingCorner_WhenFlown_ThenInspectionBarMet) {
  const auto m = load("building_corner.yaml");
  expect_inspection_bar(m, fly(m));
}

// The receded, curved, rough pit wall with saflip's defaults: the whole bar, and between the two
// rows (14 m apart, on two bench faces) the sweeps one sweep spacing apart - on the 70 deg faces
// 2.33 m (Mission::sweep_spacing_m), so 7 climbs and 6 intermediate sweeps - and over the crest
// two to four transition sweeps at one height (each a sweep event of its own), which join the
// sweeps below and above it: side overlap p5 0.72 (0.56 without them). A switch that bobbed up and
// down at a row end (the frame jumps at the bench crests) or a sweep that stepped back and forth
// over a landmark would show as more.
TEST(SimScenarios, GivenRecededPitWallDemo_WhenFlown_ThenInspectionBarMetWithSweepsOneVerticalStepApart) {
  const auto m = load("demo_pit.yaml");
  const auto r = fly(m);
  expect_inspection_bar(m, r);
  int vertical = 0;
  int horizontal = 0;
  for (const auto& e : r.events) {
    vertical += e.reason == EventReason::kVerticalSwitch && e.state == MissionState::kInspect ? 1 : 0;
    horizontal += e.reason == EventReason::kHorizontalSweep && e.state == MissionState::kInspect ? 1 : 0;
  }
  EXPECT_GE(vertical, 6);
  EXPECT_LE(vertical, 9);
  EXPECT_GE(horizontal, 9);
  EXPECT_LE(horizontal, 12);
  EXPECT_GE(r.metrics.side_overlap.p5, 0.65);
  // Adjacent sweeps overlap (0.20 with one switch between the rows).
  EXPECT_GE(r.metrics.side_overlap.median, 0.7);
}

TEST(SimScenarios, GivenWallWithGap_WhenFlown_ThenHoldOnNoSurfaceThenReturnAsConfigured) {
  const auto m = load("wall_gap.yaml");
  const auto r = fly(m);
  bool hold = false;
  bool returned = false;
  for (const auto& e : r.events) {
    hold = hold || (e.reason == EventReason::kNoSurface && e.state == MissionState::kHold);
    returned = returned || (e.reason == EventReason::kNoSurfaceReturn && e.state == MissionState::kReturn);
  }
  EXPECT_TRUE(hold);
  EXPECT_TRUE(returned);
  EXPECT_EQ(r.final_state, MissionState::kDone);
  EXPECT_TRUE(r.metrics.returned_home);
  EXPECT_GE(r.metrics.min_clearance_m, m.mission.params.safety.clearance_min_m);
}

TEST(SimScenarios, GivenBuiltInDemo_WhenParsed_ThenSameAsShippedFile) {
  saflip::sim::SimMission builtin;
  std::string error;
  ASSERT_TRUE(saflip::sim::parse_sim_mission(saflip::sim::demo_mission_yaml(), "demo", "", builtin, error)) << error;
  const auto shipped = load("demo_pit.yaml");
  EXPECT_EQ(builtin.name, shipped.name);
  EXPECT_EQ(builtin.mission.route.count, shipped.mission.route.count);
  EXPECT_TRUE(builtin.world.recession.has_value());
  EXPECT_DOUBLE_EQ(builtin.world.recession->max_m, 8.0);
}

}  // namespace
