// Captures, statistics, the flight score and metrics.json.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>

#include "saflip/sim/scoring/metrics.hpp"
#include "saflip/sim/world/scenes.hpp"

namespace saflip::sim {
namespace {

constexpr double kNorth = std::numbers::pi / 2.0;
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Captures, GivenAVehicleApproachingAViewPoseThenItIsCapturedOnceWhenWithinHalfAMetreAndFiveDegrees) {
  CaptureDetector det;
  const core::ViewPose ref{{0, 0, 10}, 0.0};
  EXPECT_FALSE(det.update(1, {{0.6, 0, 10}, 0.0}, 7, ref, 0));
  EXPECT_FALSE(det.update(2, {{0.4, 0, 10}, 6 * kDeg}, 7, ref, 0));
  EXPECT_TRUE(det.update(3, {{0.3, 0.3, 10}, -4 * kDeg}, 7, ref, 0));
  EXPECT_FALSE(det.update(4, {{0, 0, 10}, 0.0}, 7, ref, 0));
  ASSERT_EQ(det.captures().size(), 1U);
  EXPECT_EQ(det.captures()[0].t_ns, 3);
  EXPECT_NEAR(det.captures()[0].pose.p_map_m.x(), 0.3, 1e-12);  // the true pose, not the reference
  // Yaw wraps: 359 deg is 1 deg from 0.
  EXPECT_TRUE(det.update(5, {{0, 0, 10}, 2 * std::numbers::pi - 1 * kDeg}, 8, ref, 1));
}

TEST(Stats, GivenKnownSamplesThenQuantilesInterpolateBetweenOrderStatistics) {
  const std::vector<double> v = {4, 1, 3, 2, 5, std::numeric_limits<double>::quiet_NaN()};
  const Stats s = compute_stats(v);
  EXPECT_EQ(s.count, 5U);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  EXPECT_DOUBLE_EQ(s.p5, 1.2);  // position 0.05 * 4 = 0.2
  EXPECT_DOUBLE_EQ(s.p95, 4.8);
  EXPECT_DOUBLE_EQ(s.max, 5.0);
  EXPECT_TRUE(std::isnan(compute_stats({}).median));
}

// Two sweeps of three captures 20 m from the wall, 0.2 W apart along x; the second sweep is
// 0.3 H higher. Expected: forward 0.8, side 0.7, viewing distance error |20 - 18| = 2.
TEST(FlightScore, GivenTwoSweepsAlongAPlaneWallThenEveryMetricMatchesTheHandComputation) {
  std::string error;
  const auto w = World::create(make_plane_wall(PlaneWallParams{}), error);
  ASSERT_NE(w, nullptr) << error;
  ScoringParams prm;
  prm.d_view_m = 18.0;
  prm.overlap_grid_u = 50;
  prm.overlap_grid_v = 40;
  const double width = 2.0 * 20.0 * std::tan(0.5 * prm.camera.hfov_rad);
  const double height = 2.0 * 20.0 * std::tan(0.5 * prm.camera.vfov_rad);
  std::vector<Capture> caps;
  std::vector<Eigen::Vector3d> path = {{0, -30, 0}};
  for (int sweep = 0; sweep < 2; ++sweep) {
    for (int k = 0; k < 3; ++k) {
      const double x = (sweep == 0 ? k : 2 - k) * 0.2 * width;
      const core::ViewPose p{{x, -20.0, 15.0 + sweep * 0.3 * height}, kNorth};
      caps.push_back({static_cast<std::uint32_t>(caps.size()), sweep, 0, p, p});
      path.push_back(p.p_map_m);
    }
  }
  path.push_back({0.5, -30, 0});
  const FlightScore s = score_flight(*w, prm, caps, path, {});
  ASSERT_EQ(s.per_capture.size(), 6U);
  EXPECT_EQ(s.forward_overlap.count, 4U);  // 2 pairs per sweep
  EXPECT_NEAR(s.forward_overlap.median, 0.8, 1e-12);
  EXPECT_NEAR(s.forward_overlap.p5, 0.8, 1e-12);
  EXPECT_EQ(s.side_overlap.count, 3U);  // the first sweep against the second
  EXPECT_NEAR(s.side_overlap.median, 0.7, 1e-12);
  EXPECT_NEAR(s.viewing_distance_error_m.mean, 2.0, 1e-9);
  EXPECT_NEAR(s.viewing_distance_error_m.max, 2.0, 1e-9);
  EXPECT_FALSE(s.per_capture[2].forward_overlap.has_value());  // last of its sweep
  EXPECT_TRUE(s.returned_home);
  EXPECT_NEAR(s.min_clearance_m, 0.0, 1e-6);  // the path starts on the ground
  const double top = 15.0 + 0.3 * height;
  const double expected_length =
      std::hypot(10.0, 15.0) + 0.4 * width + 0.3 * height + 0.4 * width + Eigen::Vector3d(0.5, -10.0, -top).norm();
  EXPECT_NEAR(s.path_length_m, expected_length, 1e-9);
  EXPECT_TRUE(std::isnan(s.coverage));
}

TEST(MetricsJson, GivenAScoredMissionThenTheFileHasExactlyTheIssueKeysWithNullForEmptyStatistics) {
  MissionMetrics m;
  FlightScore s;
  s.viewing_distance_error_m = compute_stats(std::vector<double>{0.1, 0.3});
  s.forward_overlap = compute_stats(std::vector<double>{0.8});
  s.coverage = 0.95;
  s.min_clearance_m = 12.5;
  s.path_length_m = 420.0;
  s.returned_home = true;
  s.per_capture.resize(2);
  m.take(s);
  m.landmarks_reached = 3;
  m.landmarks_total = 3;
  m.final_state = "DONE";
  m.duration_s = 300.0;
  m.sim_speedup = 80.0;
  m.planner_cycle_us = compute_stats(std::vector<double>{50, 60, 70});
  const std::string path = (std::filesystem::temp_directory_path() / "saflip_test_metrics.json").string();
  std::string error;
  ASSERT_TRUE(write_metrics_json(path, m, error)) << error;
  std::ifstream f(path);
  const nlohmann::json j = nlohmann::json::parse(f);
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) {
    keys.insert(k);
  }
  const std::set<std::string> expected = {"viewing_distance_error_m",
                                          "forward_overlap",
                                          "side_overlap",
                                          "coverage",
                                          "min_clearance_m",
                                          "landmarks_reached",
                                          "landmarks_total",
                                          "returned_home",
                                          "final_state",
                                          "captures",
                                          "duration_s",
                                          "path_length_m",
                                          "sim_speedup",
                                          "planner_cycle_us"};
  EXPECT_EQ(keys, expected);
  EXPECT_DOUBLE_EQ(j["viewing_distance_error_m"]["mean"].get<double>(), 0.2);
  EXPECT_EQ(j["viewing_distance_error_m"].size(), 3U);
  EXPECT_TRUE(j["side_overlap"]["median"].is_null());
  EXPECT_EQ(j["captures"].get<int>(), 2);
  EXPECT_EQ(j["final_state"].get<std::string>(), "DONE");
  EXPECT_TRUE(j["returned_home"].get<bool>());
  EXPECT_DOUBLE_EQ(j["planner_cycle_us"]["p99"].get<double>(), 69.8);
  std::filesystem::remove(path);
  EXPECT_FALSE(write_metrics_json("/nonexistent/dir/metrics.json", m, error));
  EXPECT_NE(error.find("/nonexistent/dir/metrics.json"), std::string::npos);
}

}  // namespace
}  // namespace saflip::sim
