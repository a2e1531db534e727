#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "saflip/config/planner_config.hpp"

namespace saflip {
namespace {

using config::MissionFile;
constexpr double kDeg = std::numbers::pi / 180.0;

// Parses `text` as a parameter file named "p.yaml"; returns the error ("" when it loaded).
std::string params_error(const std::string& text, core::PlannerParams* out = nullptr) {
  core::PlannerParams p;
  std::string error;
  const bool ok = config::parse_planner_params(text, "p.yaml", p, error);
  if (out != nullptr) {
    *out = p;
  }
  EXPECT_EQ(ok, error.empty()) << error;
  return error;
}

TEST(PlannerConfig, GivenOnlyAVersion_WhenLoading_ThenThePapersDefaults) {
  core::PlannerParams p;
  ASSERT_EQ(params_error("version: 1\n", &p), "");
  EXPECT_DOUBLE_EQ(p.view.d_view_m, 20.0);
  EXPECT_NEAR(p.view.hfov_rad, 69.4 * kDeg, 1e-12);
  EXPECT_NEAR(p.view.vfov_rad, 45.0 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(p.view.gamma_h, 0.8);
  EXPECT_DOUBLE_EQ(p.view.gamma_v, 0.8);
  EXPECT_EQ(p.view.horizon, 5U);
  // saflip's defaults, which work on every site: yaw and offsets over a face span of d_view, each
  // view pose at d_view from its own nearest point, floors below the vehicle rejected.
  EXPECT_DOUBLE_EQ(p.view.face_span_m, 20.0);
  EXPECT_TRUE(p.view.distance_at_ref);
  EXPECT_TRUE(p.view.hov_at_level_distance);
  EXPECT_TRUE(p.view.limit_image_shift);
  EXPECT_NEAR(p.filter.ahead_rad, 90 * kDeg, 1e-12);
  EXPECT_EQ(p.view.rule, core::StepRule::kSaflip);
  EXPECT_NEAR(p.filter.floor_slope_max_rad, 30 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(p.filter.floor_min_below_m, 1.0);
  EXPECT_DOUBLE_EQ(p.safety.clearance_min_m, 5.0);
  EXPECT_EQ(p.filter.mode, core::FilterMode::kCone);
  EXPECT_TRUE(p.filter.deskew);  // the IMU's job on board (issue 11)
}

TEST(PlannerConfig, GivenEveryKey_WhenLoading_ThenEachValueArrivesInCoreUnits) {
  const std::string text = R"(version: 1
planner: {d_view_m: 15, hfov_deg: 60, vfov_deg: 40, gamma_h: 0.7, gamma_v: 0.6, horizon: 20, camera_yaw_deg: -90,
          face_span_m: 12, distance_at_ref: false, hov_at_level_distance: false, limit_image_shift: false, rule: paper}
filter: {mode: none, margin_deg: 2, range_min_m: 1, range_max_m: 80, ground_band_m: 8, floor_slope_deg: 25,
         floor_min_below_m: 2, ahead_deg: 60, deskew: false}
mission: {locality_radius_m: 1.5, return_tolerance_m: 0.25, on_no_surface: return}
safety: {clearance_min_m: 4, step_max_m: 12, lidar_max_age_s: 0.25, imu_max_age_s: 0.05, pose_max_age_s: 0.2, hold_timeout_s: 30}
geofence: {polygon: [[0, 0], [100, 0], [100, 50]], z_min_m: -20, z_max_m: 60}
)";
  core::PlannerParams p;
  ASSERT_EQ(params_error(text, &p), "");
  EXPECT_DOUBLE_EQ(p.view.d_view_m, 15.0);
  EXPECT_NEAR(p.view.hfov_rad, 60 * kDeg, 1e-12);
  EXPECT_NEAR(p.view.vfov_rad, 40 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(p.view.gamma_h, 0.7);
  EXPECT_DOUBLE_EQ(p.view.gamma_v, 0.6);
  EXPECT_EQ(p.view.horizon, 20U);
  EXPECT_NEAR(p.view.camera_yaw_rad, -90 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(p.view.face_span_m, 12.0);
  EXPECT_FALSE(p.view.distance_at_ref);
  EXPECT_FALSE(p.view.hov_at_level_distance);
  EXPECT_FALSE(p.view.limit_image_shift);
  EXPECT_NEAR(p.filter.ahead_rad, 60 * kDeg, 1e-12);
  EXPECT_EQ(p.view.rule, core::StepRule::kPaper);
  EXPECT_NEAR(p.filter.floor_slope_max_rad, 25 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(p.filter.floor_min_below_m, 2.0);
  EXPECT_EQ(p.filter.mode, core::FilterMode::kNone);
  EXPECT_NEAR(p.filter.margin_rad, 2 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(p.filter.range_min_m, 1.0);
  EXPECT_DOUBLE_EQ(p.filter.range_max_m, 80.0);
  EXPECT_DOUBLE_EQ(p.filter.ground_band_m, 8.0);
  EXPECT_FALSE(p.filter.deskew);
  EXPECT_DOUBLE_EQ(p.mission.locality_radius_m, 1.5);
  EXPECT_DOUBLE_EQ(p.mission.return_tolerance_m, 0.25);
  EXPECT_EQ(p.mission.on_no_surface, core::NoSurfaceAction::kReturn);
  EXPECT_DOUBLE_EQ(p.safety.clearance_min_m, 4.0);
  EXPECT_DOUBLE_EQ(p.safety.step_max_m, 12.0);
  EXPECT_EQ(p.safety.lidar_max_age_ns, 250'000'000);
  EXPECT_EQ(p.safety.imu_max_age_ns, 50'000'000);
  EXPECT_EQ(p.safety.pose_max_age_ns, 200'000'000);
  EXPECT_EQ(p.safety.hold_timeout_ns, 30'000'000'000);
  EXPECT_EQ(p.safety.geofence.vertex_count, 3U);
  EXPECT_EQ(p.safety.geofence.vertices_map_m[1], Eigen::Vector2d(100, 0));
  EXPECT_DOUBLE_EQ(p.safety.geofence.z_min_m, -20.0);
  EXPECT_DOUBLE_EQ(p.safety.geofence.z_max_m, 60.0);
}

TEST(PlannerConfig, GivenADViewWithoutAFaceSpan_WhenLoading_ThenTheSpanFollowsTheViewingDistance) {
  core::PlannerParams p;
  ASSERT_EQ(params_error("version: 1\nplanner: {d_view_m: 12}\nsafety: {clearance_min_m: 4}\n", &p), "");
  EXPECT_DOUBLE_EQ(p.view.face_span_m, 12.0);
  ASSERT_EQ(params_error("version: 1\nplanner: {d_view_m: 12, face_span_m: 0}\nsafety: {clearance_min_m: 4}\n", &p),
            "");
  EXPECT_DOUBLE_EQ(p.view.face_span_m, 0.0);
}

struct BadCase {
  const char* what;
  const char* text;
  std::vector<std::string> must_contain;  // file, key, expectation
};

class BadParams : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadParams, GivenABadFile_WhenLoading_ThenTheMessageNamesFileKeyAndExpectation) {
  const std::string error = params_error(GetParam().text);
  ASSERT_FALSE(error.empty()) << GetParam().what;
  EXPECT_EQ(error.rfind("p.yaml", 0), 0U) << error;
  for (const std::string& s : GetParam().must_contain) {
    EXPECT_NE(error.find(s), std::string::npos) << GetParam().what << ": '" << s << "' not in: " << error;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadParams,
    ::testing::Values(
        BadCase{
            "missing version", "planner: {d_view_m: 20}\n", {"p.yaml:1: key 'version': missing, expected version: 1"}},
        BadCase{"wrong version", "version: 2\n", {"'version'", "[1, 1]", "got 2"}},
        BadCase{"unknown top key", "version: 1\nplaner: {}\n", {"p.yaml:2", "'planer'", "unknown key", "planner"}},
        BadCase{"unknown nested key",
                "version: 1\nplanner:\n  d_veiw_m: 20\n",
                {"p.yaml:3", "'planner.d_veiw_m'", "d_view_m"}},
        BadCase{"wrong type",
                "version: 1\nplanner: {gamma_h: high}\n",
                {"'planner.gamma_h'", "a number in (0, 1)", "'high'"}},
        BadCase{"yes for a boolean",
                "version: 1\nplanner: {distance_at_ref: yes}\n",
                {"'planner.distance_at_ref'", "true or false", "'yes'"}},
        BadCase{
            "negative face span", "version: 1\nplanner: {face_span_m: -1}\n", {"'planner.face_span_m'", "[0, 1000]"}},
        BadCase{"unknown rule", "version: 1\nplanner: {rule: flip}\n", {"'planner.rule'", "saflip, paper", "'flip'"}},
        BadCase{"floor slope 90",
                "version: 1\nfilter: {floor_slope_deg: 90}\n",
                {"'filter.floor_slope_deg'", "[0, 90)", "got 90"}},
        BadCase{"list for a number", "version: 1\nplanner: {d_view_m: [1, 2]}\n", {"'planner.d_view_m'", "a list"}},
        BadCase{"gamma = 1", "version: 1\nplanner: {gamma_v: 1.0}\n", {"'planner.gamma_v'", "(0, 1)", "got 1.0"}},
        BadCase{"gamma = 0", "version: 1\nplanner: {gamma_h: 0}\n", {"'planner.gamma_h'", "(0, 1)"}},
        BadCase{
            "N < 1", "version: 1\nplanner: {horizon: 0}\n", {"'planner.horizon'", "an integer in [1, 64]", "got 0"}},
        BadCase{"N not an integer", "version: 1\nplanner: {horizon: 2.5}\n", {"'planner.horizon'", "integer"}},
        BadCase{"d_view <= clearance",
                "version: 1\nplanner: {d_view_m: 5}\n",
                {"'planner.d_view_m'", "greater than safety.clearance_min_m (5)", "got 5"}},
        BadCase{"d_view <= raised clearance",
                "version: 1\nsafety: {clearance_min_m: 25}\n",
                {"'planner.d_view_m'", "greater than safety.clearance_min_m (25)"}},
        BadCase{
            "bad filter mode", "version: 1\nfilter: {mode: cylinder}\n", {"'filter.mode'", "none, cone", "'cylinder'"}},
        BadCase{"deskew not a boolean",
                "version: 1\nfilter:\n  deskew: yes\n",
                {"'filter.deskew'", "expected true or false", "'yes'", ":3:"}},
        BadCase{"ahead past square",
                "version: 1\nfilter: {ahead_deg: 120}\n",
                {"'filter.ahead_deg'", "[0, 90]", "got 120"}},
        BadCase{"range order",
                "version: 1\nfilter: {range_min_m: 50, range_max_m: 40}\n",
                {"'filter.range_max_m'", "greater than filter.range_min_m"}},
        BadCase{
            "negative age", "version: 1\nsafety: {pose_max_age_s: -1}\n", {"'safety.pose_max_age_s'", "(0, 86400]"}},
        BadCase{"nan", "version: 1\nsafety: {step_max_m: .nan}\n", {"'safety.step_max_m'"}},
        BadCase{"duplicate key", "version: 1\nplanner: {horizon: 5, horizon: 6}\n", {"'planner.horizon'", "twice"}},
        BadCase{"polygon too short",
                "version: 1\ngeofence: {polygon: [[0, 0], [1, 1]]}\n",
                {"'geofence.polygon'", "3..32"}},
        BadCase{"polygon entry",
                "version: 1\ngeofence: {polygon: [[0, 0], [1, x], [2, 2]]}\n",
                {"'geofence.polygon[1]'", "finite number", "'x'"}},
        BadCase{"z band", "version: 1\ngeofence: {z_min_m: 10, z_max_m: 0}\n", {"'geofence.z_max_m'", "z_min_m"}},
        BadCase{"bad waypoint", "version: 1\nwaypoints: [[1, 2]]\n", {"'waypoints[0]'", "3 numbers"}},
        BadCase{"not a map", "- 1\n- 2\n", {"(top level)", "a map"}},
        BadCase{"empty file", "", {"(top level)", "got nothing"}},
        BadCase{"syntax", "version: 1\nplanner: {d_view_m: 20\n", {"p.yaml:", "not valid YAML"}}));

TEST(MissionConfig, GivenAMissionFile_WhenLoading_ThenWaypointsAndParameters) {
  MissionFile m;
  std::string error;
  ASSERT_TRUE(config::parse_mission("version: 1\nwaypoints: [[20, 0, 0], [20, 40, -10]]\nplanner: {horizon: 7}\n",
                                    "m.yaml", m, error))
      << error;
  ASSERT_EQ(m.route.count, 2U);
  EXPECT_EQ(m.route.waypoints_map_m[1], Eigen::Vector3d(20, 40, -10));
  EXPECT_EQ(m.params.view.horizon, 7U);
}

TEST(MissionConfig, GivenNoWaypoints_WhenLoadingAMission_ThenMissingRequiredKey) {
  MissionFile m;
  std::string error;
  EXPECT_FALSE(config::parse_mission("version: 1\n", "m.yaml", m, error));
  EXPECT_NE(error.find("m.yaml:1: key 'waypoints': missing, expected"), std::string::npos) << error;
  EXPECT_FALSE(config::parse_mission("version: 1\nwaypoints: []\n", "m.yaml", m, error));
  EXPECT_NE(error.find("1..256"), std::string::npos) << error;
}

TEST(PlannerConfig, GivenFilesOnDisk_WhenLoading_ThenMissingFilesAreReportedAndGoodOnesLoad) {
  const auto dir = std::filesystem::temp_directory_path() / ("saflip_cfg_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string good = (dir / "good.yaml").string();
  std::ofstream(good) << "version: 1\nplanner:\n  horizon: 9\n";
  core::PlannerParams p;
  std::string error;
  ASSERT_TRUE(config::load_planner_params(good, p, error)) << error;
  EXPECT_EQ(p.view.horizon, 9U);
  const std::string missing = (dir / "missing.yaml").string();
  EXPECT_FALSE(config::load_planner_params(missing, p, error));
  EXPECT_EQ(error, missing + ": cannot open the file");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace saflip
