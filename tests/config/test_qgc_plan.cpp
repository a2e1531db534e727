// Routes from QGroundControl (issue 14, section 7): a plan written by hand in QGC's format
// (docs.qgroundcontrol.com, "Plan File Format"; QGC's MissionItem::load for the older
// `coordinate` form and null for NaN) becomes map waypoints about the mission's origin, and every
// item, frame or file that saflip would not fly as drawn is refused by its index with what was
// expected - in the plan reader and through the mission file's `waypoints: {qgc_plan, origin}`.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "saflip/config/planner_config.hpp"
#include "saflip/config/qgc_plan.hpp"

namespace saflip::config {
namespace {

using nlohmann::json;
constexpr double kDeg = std::numbers::pi / 180.0;
// The shipped example's origin, near the Aitik open pit (sim/missions/plane_wall_qgc.yaml).
const Geodetic kOrigin{67.0735 * kDeg, 20.955 * kDeg, 385.0};
// map (30, 0, 10) about kOrigin, computed outside saflip (a separate Python implementation of
// geodetic <-> ECEF <-> ENU), to the 1e-10 deg QGC-style precision of the example plan.
constexpr double kEast30Lat_deg = 67.0734999985;
constexpr double kEast30Lon_deg = 20.9556898004;

json waypoint(double lat_deg, double lon_deg, double alt_m, int frame = 3) {
  return {{"AMSLAltAboveTerrain", nullptr},
          {"Altitude", alt_m},
          {"AltitudeMode", 1},
          {"autoContinue", true},
          {"command", 16},
          {"doJumpId", 2},
          {"frame", frame},
          {"params", {0, 0, 0, nullptr, lat_deg, lon_deg, alt_m}},
          {"type", "SimpleItem"}};
}
json command(int cmd, int frame = 2) {
  return {{"autoContinue", true},
          {"command", cmd},
          {"frame", frame},
          {"params", {0, 0, 0, 0, 0, 0, 0}},
          {"type", "SimpleItem"}};
}

// A plan as QGC writes one: take-off, two waypoints (relative altitude, then AMSL), return.
json good_plan() {
  json takeoff = command(22, 3);
  takeoff["params"] = {0, 0, 0, nullptr, 67.0733, 20.9545, 10};
  return {
      {"fileType", "Plan"},
      {"geoFence", {{"circles", json::array()}, {"polygons", json::array()}, {"version", 2}}},
      {"groundStation", "QGroundControl"},
      {"mission",
       {{"cruiseSpeed", 15},
        {"firmwareType", 12},
        {"globalPlanAltitudeMode", 1},
        {"hoverSpeed", 5},
        {"items",
         {takeoff, waypoint(67.0735, 20.955, 10.0), waypoint(kEast30Lat_deg, kEast30Lon_deg, 395.0, 0), command(20)}},
        {"plannedHomePosition", {67.0733, 20.9545, 385}},
        {"vehicleType", 2},
        {"version", 2}}},
      {"rallyPoints", {{"points", json::array()}, {"version", 2}}},
      {"version", 1}};
}

std::string plan_error(const std::string& text) {
  core::MissionRoute route;
  route.add(Eigen::Vector3d(1, 2, 3));
  std::string error;
  EXPECT_FALSE(parse_qgc_plan(text, "route.plan", kOrigin, route, error)) << text;
  EXPECT_EQ(route.count, 1U) << "a refused plan must leave the route as it was";
  return error;
}

TEST(QgcPlan, GivenAPlanAsQgcWritesIt_WhenRead_ThenItsWaypointsInMapAndTakeoffAndReturnAreNotLandmarks) {
  core::MissionRoute route;
  std::string error;
  ASSERT_TRUE(parse_qgc_plan(good_plan().dump(4), "route.plan", kOrigin, route, error)) << error;
  ASSERT_EQ(route.count, 2U);
  // Relative altitude 10 m at the origin's own latitude and longitude: straight above it.
  EXPECT_NEAR((route.waypoints_map_m[0] - Eigen::Vector3d(0, 0, 10)).norm(), 0.0, 1e-6);
  // 395 m AMSL is 10 m above the origin's 385 m: the two frames agree; east as computed outside.
  EXPECT_NEAR((route.waypoints_map_m[1] - Eigen::Vector3d(30, 0, 10)).norm(), 0.0, 1e-3);
}

TEST(QgcPlan, GivenQgcsOlderItemFormWithACoordinate_WhenRead_ThenTheSameWaypoint) {
  json plan = good_plan();
  json& item = plan["mission"]["items"][2];
  item["coordinate"] = {kEast30Lat_deg, kEast30Lon_deg, 10.0};
  item["params"] = {0, 0, 0, nullptr};
  item["frame"] = 3;
  core::MissionRoute route;
  std::string error;
  ASSERT_TRUE(parse_qgc_plan(plan.dump(), "route.plan", kOrigin, route, error)) << error;
  EXPECT_NEAR((route.waypoints_map_m[1] - Eigen::Vector3d(30, 0, 10)).norm(), 0.0, 1e-3);
}

TEST(QgcPlan, GivenTheShippedExamplePlan_WhenRead_ThenPlaneWallsWaypointsWithinOneCentimetre) {
  core::MissionRoute route;
  std::string error;
  ASSERT_TRUE(load_qgc_plan(std::string(SAFLIP_SOURCE_DIR) + "/sim/missions/plane_wall.plan", kOrigin, route, error))
      << error;
  const std::vector<Eigen::Vector3d> expected{{-30, 0, 10}, {30, 0, 10}, {30, 0, 20}, {-30, 0, 20}};
  ASSERT_EQ(route.count, expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_LT((route.waypoints_map_m[i] - expected[i]).norm(), 0.01)
        << i << ": " << route.waypoints_map_m[i].transpose();
  }
}

struct BadPlan {
  const char* name;
  std::string text;
  std::vector<std::string> needles;
};

json with_item(std::size_t i, const json& item) {
  json p = good_plan();
  p["mission"]["items"][i] = item;
  return p;
}
json with_param(std::size_t k, const json& v) {
  json p = good_plan();
  p["mission"]["items"][1]["params"][k] = v;
  return p;
}
json with(const json::json_pointer& at, const json& v) {
  json p = good_plan();
  p[at] = v;
  return p;
}
json without(const std::string& key) {
  json p = good_plan();
  p.erase(key);
  return p;
}
json many_waypoints(std::size_t n) {
  json p = good_plan();
  json items = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    items.push_back(waypoint(67.0735, 20.955, 10.0 + static_cast<double>(i % 10)));
  }
  p["mission"]["items"] = items;
  return p;
}

class QgcPlanRefusal : public ::testing::TestWithParam<BadPlan> {};

TEST_P(QgcPlanRefusal, GivenABadPlan_WhenRead_ThenRefusedNamingTheFileTheItemAndWhatWasExpected) {
  const std::string e = plan_error(GetParam().text);
  EXPECT_EQ(e.rfind("route.plan: ", 0), 0U) << e;
  for (const std::string& n : GetParam().needles) {
    EXPECT_NE(e.find(n), std::string::npos) << "'" << n << "' not in: " << e;
  }
}

const json kSurvey = {{"type", "ComplexItem"}, {"complexItemType", "survey"}, {"version", 5}};

INSTANTIATE_TEST_SUITE_P(
    Each, QgcPlanRefusal,
    ::testing::Values(
        BadPlan{"not_json", "{\"fileType\": \"Plan\",", {"not valid JSON", "line 1"}},
        BadPlan{"not_an_object", "[1, 2]", {"(top level)", "a QGroundControl plan"}},
        BadPlan{
            "wrong_file_type", with("/fileType"_json_pointer, "GeoFence").dump(), {"fileType", "\"Plan\"", "GeoFence"}},
        BadPlan{"no_file_type", without("fileType").dump(), {"fileType", "nothing"}},
        BadPlan{"version", with("/version"_json_pointer, 2).dump(), {"route.plan: version: expected 1", "got 2"}},
        BadPlan{"mission_version", with("/mission/version"_json_pointer, 3).dump(), {"mission.version", "expected 2"}},
        BadPlan{"no_mission", without("mission").dump(), {"mission", "mission object"}},
        BadPlan{
            "no_items", with("/mission/items"_json_pointer, json::array()).dump(), {"mission.items", "at least one"}},
        BadPlan{"item_not_object", with_item(1, 5).dump(), {"mission.items[1] (QGC item 2)", "a mission item"}},
        BadPlan{"survey",
                with_item(1, kSurvey).dump(),
                {"mission.items[1] (QGC item 2)", "ComplexItem", "survey", "waypoints"}},
        BadPlan{"no_type",
                with("/mission/items/1/type"_json_pointer, nullptr).dump(),
                {"items[1] (QGC item 2).type", "\"SimpleItem\""}},
        BadPlan{"land",
                with_item(2, command(21, 3)).dump(),
                {"mission.items[2] (QGC item 3).command", "command 21 (land)", "expected 16 (waypoint)"}},
        BadPlan{"jump", with_item(2, command(177)).dump(), {"items[2]", "command 177 (jump)"}},
        BadPlan{"camera", with_item(2, command(206)).dump(), {"items[2]", "command 206 (camera)"}},
        BadPlan{"loiter", with_item(2, command(19, 3)).dump(), {"items[2]", "command 19 (loiter)"}},
        BadPlan{"unknown_command",
                with_item(2, command(4242)).dump(),
                {"items[2]", "command 4242 is not supported", "expected 16"}},
        BadPlan{"command_as_text",
                with("/mission/items/1/command"_json_pointer, "16").dump(),
                {"items[1] (QGC item 2).command", "a MAVLink command number", "\"16\""}},
        BadPlan{"no_frame",
                with("/mission/items/1/frame"_json_pointer, nullptr).dump(),
                {"items[1] (QGC item 2).frame", "frame number"}},
        BadPlan{"terrain_frame",
                with("/mission/items/1/frame"_json_pointer, 10).dump(),
                {"items[1] (QGC item 2).frame", "frame 10", "terrain", "expected 0", "or 3"}},
        BadPlan{"local_frame", with("/mission/items/1/frame"_json_pointer, 1).dump(), {"frame 1", "local frame"}},
        BadPlan{"params_missing",
                with("/mission/items/1/params"_json_pointer, nullptr).dump(),
                {"items[1] (QGC item 2).params", "parameters"}},
        BadPlan{"params_short",
                with("/mission/items/1/params"_json_pointer, {0, 0, 0, 0, 67.0, 20.9}).dump(),
                {"items[1] (QGC item 2).params", "expected 7 values"}},
        BadPlan{"latitude_null",
                with_param(4, nullptr).dump(),
                {"items[1] (QGC item 2).params[4]", "latitude in degrees in [-90, 90]", "null"}},
        BadPlan{"latitude_range", with_param(4, 91.0).dump(), {"params[4]", "[-90, 90]", "91"}},
        BadPlan{"longitude_range", with_param(5, -180.5).dump(), {"params[5]", "longitude", "[-180, 180]"}},
        BadPlan{"altitude_text", with_param(6, "10").dump(), {"params[6]", "altitude in metres"}},
        BadPlan{"altitude_range", with_param(6, 1e6).dump(), {"params[6]", "[-2000, 10000]"}},
        BadPlan{"far_from_origin",
                with_param(4, 67.6).dump(),
                {"items[1] (QGC item 2).params", "within 10 km", "58.", "waypoints.origin"}},
        BadPlan{"takeoff_late",
                with_item(3, command(22, 3)).dump(),
                {"items[3] (QGC item 4)", "take-off", "before the first waypoint"}},
        BadPlan{"return_early",
                with_item(1, command(20)).dump(),
                {"items[1] (QGC item 2)", "return to launch", "last item"}},
        BadPlan{"no_waypoint",
                with("/mission/items"_json_pointer, {command(22, 3), command(20)}).dump(),
                {"mission.items", "no waypoint"}},
        BadPlan{"too_many", many_waypoints(257).dump(), {"mission.items[256] (QGC item 257)", "at most 256"}},
        BadPlan{"fence",
                with("/geoFence/polygons"_json_pointer, {{{"inclusion", true}, {"polygon", {{67.0, 20.9}}}}}).dump(),
                {"geoFence.polygons", "mission file's geofence"}},
        BadPlan{"fence_v1",
                with("/geoFence/polygon"_json_pointer, {{67.0, 20.9}}).dump(),
                {"geoFence.polygon", "expected none"}},
        BadPlan{"rally",
                with("/rallyPoints/points"_json_pointer, {{67.0, 20.9, 20}}).dump(),
                {"rallyPoints.points", "not flown"}}),
    [](const ::testing::TestParamInfo<BadPlan>& i) { return std::string(i.param.name); });

TEST(QgcPlan, GivenAMissingFile_WhenLoaded_ThenTheFileNamed) {
  core::MissionRoute route;
  std::string error;
  EXPECT_FALSE(load_qgc_plan("no/such/route.plan", kOrigin, route, error));
  EXPECT_EQ(error, "no/such/route.plan: cannot open the file");
}

// The mission file's side: `waypoints: {qgc_plan: FILE, origin: {...}}`, FILE relative to the
// mission file's folder whatever the working directory.
class QgcMission : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("saflip_qgc_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_ / "plans");
    std::ofstream(dir_ / "plans" / "route.plan") << good_plan().dump(4);
    json bad = good_plan();
    bad["mission"]["items"][2] = command(21, 3);
    std::ofstream(dir_ / "plans" / "land.plan") << bad.dump(4);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Writes `waypoints` into m.yaml and loads it; the error ("" when it loaded).
  std::string load(const std::string& waypoints, MissionFile* out = nullptr) {
    const std::string path = (dir_ / "m.yaml").string();
    std::ofstream(path) << "version: 1\nplanner: {horizon: 5}\nwaypoints:\n" << waypoints;
    MissionFile m;
    std::string error;
    const bool ok = load_mission(path, m, error);
    EXPECT_EQ(ok, error.empty()) << error;
    if (out != nullptr) {
      *out = m;
    }
    return error;
  }
  static constexpr const char* kOriginYaml = "  origin: {lat_deg: 67.0735, lon_deg: 20.955, alt_amsl_m: 385}\n";
  std::filesystem::path dir_;
};

TEST_F(QgcMission, GivenAPlanBesideTheMissionFile_WhenLoaded_ThenItsWaypoints) {
  MissionFile m;
  ASSERT_EQ(load(std::string("  qgc_plan: plans/route.plan\n") + kOriginYaml, &m), "");
  ASSERT_EQ(m.route.count, 2U);
  EXPECT_NEAR((m.route.waypoints_map_m[1] - Eigen::Vector3d(30, 0, 10)).norm(), 0.0, 1e-3);
  EXPECT_EQ(m.params.view.horizon, 5U);
}

TEST_F(QgcMission, GivenABadPlan_WhenLoaded_ThenTheMissionKeyAndThePlansItemNamed) {
  const std::string e = load(std::string("  qgc_plan: plans/land.plan\n") + kOriginYaml);
  EXPECT_NE(e.find("m.yaml:4: key 'waypoints.qgc_plan': "), std::string::npos) << e;
  EXPECT_NE(e.find("land.plan: mission.items[2] (QGC item 3).command: command 21 (land)"), std::string::npos) << e;
}

TEST_F(QgcMission, GivenAMissingPlan_WhenLoaded_ThenBothFilesNamed) {
  const std::string e = load(std::string("  qgc_plan: plans/none.plan\n") + kOriginYaml);
  EXPECT_NE(e.find("m.yaml:4: key 'waypoints.qgc_plan': "), std::string::npos) << e;
  EXPECT_NE(e.find((dir_ / "plans" / "none.plan").string() + ": cannot open the file"), std::string::npos) << e;
}

TEST_F(QgcMission, GivenABadOrigin_WhenLoaded_ThenTheOriginsKeyNamed) {
  const std::string plan = "  qgc_plan: plans/route.plan\n";
  EXPECT_NE(load(plan).find("key 'waypoints.origin': missing, expected {lat_deg, lon_deg, alt_amsl_m}"),
            std::string::npos);
  EXPECT_NE(
      load(plan + "  origin: {lat_deg: 67.0735, lon_deg: 20.955}\n").find("key 'waypoints.origin.alt_amsl_m': missing"),
      std::string::npos);
  EXPECT_NE(load(plan + "  origin: {lat_deg: 95, lon_deg: 20.955, alt_amsl_m: 385}\n")
                .find("key 'waypoints.origin.lat_deg': expected"),
            std::string::npos);
  EXPECT_NE(load(plan + "  origin: {lat_deg: 67, lon_deg: .nan, alt_amsl_m: 385}\n")
                .find("key 'waypoints.origin.lon_deg': expected"),
            std::string::npos);
  EXPECT_NE(load(plan + "  origin: {lat_deg: 67, lon_deg: 20, alt_m: 385}\n").find("alt_m"), std::string::npos);
}

TEST_F(QgcMission, GivenNoPlanOrAnUnknownKey_WhenLoaded_ThenNamed) {
  EXPECT_NE(load(kOriginYaml).find("key 'waypoints.qgc_plan': missing"), std::string::npos);
  EXPECT_NE(load(std::string("  qgc_plan: [a, b]\n") + kOriginYaml).find("key 'waypoints.qgc_plan': expected"),
            std::string::npos);
  EXPECT_NE(load(std::string("  qgc_plan: plans/route.plan\n  kml: x.kml\n") + kOriginYaml).find("kml"),
            std::string::npos);
}

}  // namespace
}  // namespace saflip::config
