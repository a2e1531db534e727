// Mission files are checked before anything flies: every bad key is named with the file and what
// was expected (DESIGN 8, 11).
#include <gtest/gtest.h>

#include <string>

#include "saflip/sim/run/sim_mission.hpp"

namespace {

const std::string kGood = R"(version: 1
name: t
world: {kind: plane_wall}
vehicle: {start: [0, -25, 10, 90]}
waypoints: [[0, 0, 10], [20, 0, 10]]
)";

std::string parse_error(const std::string& text) {
  saflip::sim::SimMission m;
  std::string error;
  EXPECT_FALSE(saflip::sim::parse_sim_mission(text, "m.yaml", "", m, error)) << text;
  return error;
}

TEST(SimMissionFile, GivenMinimalMission_WhenParsed_ThenDefaultsFilledIn) {
  saflip::sim::SimMission m;
  std::string error;
  ASSERT_TRUE(saflip::sim::parse_sim_mission(kGood, "m.yaml", "", m, error)) << error;
  EXPECT_EQ(m.name, "t");
  EXPECT_EQ(m.world.kind, saflip::sim::WorldKind::kPlaneWall);
  EXPECT_EQ(m.mission.route.count, 2U);
  EXPECT_DOUBLE_EQ(m.mission.params.view.d_view_m, 20.0);
  EXPECT_NEAR(m.start.yaw_rad, 1.5707963, 1e-6);
  EXPECT_EQ(m.lidar.model, saflip::drivers::velodyne::Model::kVlp16);
}

TEST(SimMissionFile, GivenUnknownTopLevelKey_WhenParsed_ThenNamed) {
  const std::string e = parse_error(kGood + "wheather: sunny\n");
  EXPECT_NE(e.find("m.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("wheather"), std::string::npos) << e;
}

TEST(SimMissionFile, GivenUnknownWorldKind_WhenParsed_ThenKeyAndChoicesNamed) {
  std::string text = kGood;
  text.replace(text.find("plane_wall"), 10, "volcano");
  const std::string e = parse_error(text);
  EXPECT_NE(e.find("world.kind"), std::string::npos) << e;
  EXPECT_NE(e.find("pit_wall"), std::string::npos) << e;
}

TEST(SimMissionFile, GivenMissingStart_WhenParsed_ThenVehicleStartNamed) {
  std::string text = kGood;
  text.replace(text.find("{start: [0, -25, 10, 90]}"), 25, "{speed_max_mps: 3}");
  EXPECT_NE(parse_error(text).find("vehicle.start"), std::string::npos);
}

TEST(SimMissionFile, GivenWrongTypesAndRanges_WhenParsed_ThenEachNamed) {
  EXPECT_NE(parse_error(kGood + "lidar: {rpm: fast}\n").find("lidar.rpm"), std::string::npos);
  EXPECT_NE(parse_error(kGood + "lidar: {rpm: 5000}\n").find("lidar.rpm"), std::string::npos);
  EXPECT_NE(parse_error(kGood + "lidar: {model: hdl64}\n").find("lidar.model"), std::string::npos);
  EXPECT_NE(parse_error(kGood + "sim: {cycle_hz: 0}\n").find("sim.cycle_hz"), std::string::npos);
  EXPECT_NE(parse_error(kGood + "roi: {z_min_m: 5, z_max_m: 1}\n").find("roi.z_min_m"), std::string::npos);
  EXPECT_NE(parse_error(kGood + "roi: {kinds: [lava]}\n").find("roi.kinds"), std::string::npos);
  // The planner's own sections are checked by the planner's loader, with the same file name.
  EXPECT_NE(parse_error(kGood + "planner: {gamma_h: 1.5}\n").find("planner.gamma_h"), std::string::npos);
}

TEST(SimMissionFile, GivenBadName_WhenParsed_ThenRefusedBecauseItNamesAFolder) {
  std::string text = kGood;
  text.replace(text.find("name: t"), 7, "name: ../etc");
  EXPECT_NE(parse_error(text).find("name"), std::string::npos);
}

TEST(SimMissionFile, GivenRecessionOnAPlaneWall_WhenParsed_ThenRefused) {
  EXPECT_NE(parse_error("version: 1\nname: t\nworld: {kind: plane_wall, recession: {max_m: 3}}\n"
                        "vehicle: {start: [0, -25, 10, 90]}\nwaypoints: [[0, 0, 10]]\n")
                .find("world.recession"),
            std::string::npos);
}

TEST(SimMissionFile, GivenMeshWorldWithoutPath_WhenParsed_ThenPathAsked) {
  EXPECT_NE(parse_error("version: 1\nname: t\nworld: {kind: mesh}\nvehicle: {start: [0, -25, 10, 90]}\n"
                        "waypoints: [[0, 0, 10]]\n")
                .find("world.mesh"),
            std::string::npos);
}

TEST(SimMissionFile, GivenNotYaml_WhenParsed_ThenLineNamed) {
  const std::string e = parse_error("version: 1\nname: [unclosed\n");
  EXPECT_NE(e.find("m.yaml:"), std::string::npos) << e;
}

TEST(SimMissionFile, GivenMissingFile_WhenLoaded_ThenPathNamed) {
  saflip::sim::SimMission m;
  std::string error;
  EXPECT_FALSE(saflip::sim::load_sim_mission("/nonexistent/dir/m.yaml", m, error));
  EXPECT_NE(error.find("/nonexistent/dir/m.yaml"), std::string::npos);
}

// The route drawn in QGroundControl (sim/missions/plane_wall_qgc.yaml, issue 14 section 7) is
// plane_wall's: the same landmarks within 1 cm, and the rest of the mission unchanged.
TEST(SimMissionFile, GivenPlaneWallDrawnInQgc_WhenLoaded_ThenPlaneWallsWaypointsWithinOneCentimetre) {
  const std::string dir = std::string(SAFLIP_SOURCE_DIR) + "/sim/missions/";
  saflip::sim::SimMission enu;
  saflip::sim::SimMission qgc;
  std::string error;
  ASSERT_TRUE(saflip::sim::load_sim_mission(dir + "plane_wall.yaml", enu, error)) << error;
  ASSERT_TRUE(saflip::sim::load_sim_mission(dir + "plane_wall_qgc.yaml", qgc, error)) << error;
  ASSERT_EQ(qgc.mission.route.count, enu.mission.route.count);
  for (std::uint32_t i = 0; i < enu.mission.route.count; ++i) {
    EXPECT_LT((qgc.mission.route.waypoints_map_m[i] - enu.mission.route.waypoints_map_m[i]).norm(), 0.01) << i;
  }
  EXPECT_EQ(qgc.start.p_map_m, enu.start.p_map_m);
  EXPECT_EQ(qgc.mission.params.safety.geofence.vertex_count, enu.mission.params.safety.geofence.vertex_count);
  EXPECT_EQ(qgc.mission.params.view.d_view_m, enu.mission.params.view.d_view_m);
  EXPECT_EQ(qgc.world.kind, enu.world.kind);
}

}  // namespace
