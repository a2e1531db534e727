// The simulator's libraries end to end, without the planner: a scripted two-row inspection of the
// receded pit wall, its view poses computed from the TRUE surface (what a perfect planner would
// command), flown by the multirotor in gusts; captures detected, scored, logged to MCAP and
// reported. The numbers must meet issue 6's bars - which checks that scoring and the vehicle
// agree with each other, not the planner.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "saflip/rt/log/flight_log.hpp"
#include "saflip/sim/report/report.hpp"
#include "saflip/sim/scoring/metrics.hpp"
#include "saflip/sim/vehicle/multirotor.hpp"
#include "saflip/sim/world/scenes.hpp"

namespace saflip::sim {

using rt::log::FlightLog;
namespace {

constexpr std::int64_t kStep = 20'000'000;  // 50 Hz

// A view pose d_view out along the true face normal from the face point a horizontal ray at
// height z meets, looking at it (yaw only): what a perfect planner would command there.
core::ViewPose stand_off(const World& world, double x, double z, double d_view) {
  Ray r;
  r.origin_m = {static_cast<float>(x), -60.0F, static_cast<float>(z)};
  r.direction = {0.0F, 1.0F, 0.0F};
  const RayHit h = world.cast(r);
  const Eigen::Vector3d hit(x, -60.0 + static_cast<double>(h.distance), z);
  // Close to the face its nearest point is on the face, not on the floor or a berm.
  const Eigen::Vector3d near = hit - Eigen::Vector3d(0, 3, 0);
  SurfacePoint foot;
  world.nearest(near, 50.0, foot);
  const Eigen::Vector3d p = foot.p_map_m + (near - foot.p_map_m).normalized() * d_view;
  const Eigen::Vector3d to = foot.p_map_m - p;
  return {p, std::atan2(to.y(), to.x())};
}

TEST(Pipeline, GivenAScriptedTwoRowInspectionOfTheRecededPitWallThenTheMetricsMeetTheIssueBars) {
  PitWallParams wall;
  wall.length_m = 140.0;
  wall.benches = 2;
  Recession rec;
  rec.half_width_m = 70.0;
  std::string error;
  const auto world = World::create(make_pit_wall(wall, &rec), error);
  ASSERT_NE(world, nullptr) << error;

  ScoringParams prm;
  prm.d_view_m = 20.0;
  prm.overlap_grid_u = 24;
  prm.overlap_grid_v = 16;
  const double gamma = 0.8;
  const double d_hov = 2.0 * std::tan(0.5 * prm.camera.hfov_rad) * prm.d_view_m * (1.0 - gamma);
  const double d_vov = 2.0 * std::tan(0.5 * prm.camera.vfov_rad) * prm.d_view_m * (1.0 - gamma);

  // Row 1 eastward at 12 m, row 2 westward one vertical step higher.
  std::vector<core::ViewPose> refs;
  std::vector<int> sweep;
  for (int row = 0; row < 2; ++row) {
    for (int k = 0; k < 9; ++k) {
      const double x = -22.0 + d_hov * (row == 0 ? k : 8 - k);
      refs.push_back(stand_off(*world, x, 6.0 + row * d_vov, prm.d_view_m));
      sweep.push_back(row);
    }
  }
  VehicleParams vp;
  vp.wind.gust_std_mps = 1.0;
  const core::ViewPose home{{-22.0, -40.0, 12.0}, std::numbers::pi / 2};
  Multirotor uav(vp, home, 0);
  CaptureDetector detector;
  const std::filesystem::path out = std::filesystem::path(SAFLIP_TEST_OUTPUT_DIR) / "pipeline";
  std::filesystem::create_directories(out);
  FlightLog log;
  ASSERT_TRUE(log.open((out / "flight.mcap").string(), error)) << error;
  std::vector<Eigen::Vector3d> landmarks = {refs.front().p_map_m, refs[8].p_map_m, refs.back().p_map_m};
  log.landmarks(0, landmarks);
  log.event(0, "IDLE", "INSPECT", "scripted start");

  std::vector<Eigen::Vector3d> path = {uav.state().p_map_m};
  std::vector<Eigen::Vector2d> distance_series;
  auto fly_to = [&](const core::ViewPose& ref, std::uint32_t id, int sw, bool capture) {
    uav.set_reference(ref);
    log.reference(uav.state().t_ns, ref);
    for (int i = 0; i < 1500; ++i) {
      uav.step(kStep);
      path.push_back(uav.state().p_map_m);
      if (i % 5 == 0) {
        log.vehicle_pose(uav.state().t_ns, uav.true_pose());
        log.pose_estimate(uav.state().t_ns, uav.estimate().to_pose());
        const auto d =
            true_viewing_distance(*world, prm.camera, uav.true_view_pose(), prm.max_range_m, prm.distance_grid);
        if (d) {
          distance_series.emplace_back(static_cast<double>(uav.state().t_ns) * 1e-9, *d);
        }
      }
      if (capture && detector.update(uav.state().t_ns, uav.true_view_pose(), id, ref, sw)) {
        const auto& c = detector.captures().back();
        log.capture(c.t_ns, static_cast<std::uint32_t>(detector.captures().size() - 1), c.pose, {0.2, 0.8, 0.2, 1.0});
        return true;
      }
      if (!capture && (uav.state().p_map_m - ref.p_map_m).norm() < 0.3) {
        return true;
      }
    }
    return false;
  };
  for (std::size_t i = 0; i < refs.size(); ++i) {
    ASSERT_TRUE(fly_to(refs[i], static_cast<std::uint32_t>(i), sweep[i], true)) << "view pose " << i << " not reached";
  }
  log.event(uav.state().t_ns, "INSPECT", "RETURN", "last landmark reached");
  ASSERT_TRUE(fly_to(home, 1000, 0, false));
  log.event(uav.state().t_ns, "RETURN", "DONE", "home");
  ASSERT_TRUE(log.close(error)) << error;

  RegionOfInterest roi;
  roi.polygon_xy_m = {{-10, -20}, {10, -20}, {10, 40}, {-10, 40}};
  roi.z_min_m = 8.0;
  roi.z_max_m = 17.0;
  roi.kinds = {SurfaceKind::kFace};
  const auto samples = sample_roi_surface(world->mesh(), roi, 1.0, 1);
  const FlightScore score = score_flight(*world, prm, detector.captures(), path, samples);

  EXPECT_EQ(score.per_capture.size(), refs.size());
  EXPECT_LE(score.viewing_distance_error_m.mean, 0.5);
  EXPECT_LE(score.viewing_distance_error_m.p95, 1.5);
  EXPECT_NEAR(score.forward_overlap.median, gamma, 0.05);
  EXPECT_GE(score.forward_overlap.p5, gamma - 0.15);
  EXPECT_NEAR(score.side_overlap.median, gamma, 0.1);
  EXPECT_GE(score.coverage, 0.9);
  EXPECT_GE(score.min_clearance_m, 5.0);
  EXPECT_TRUE(score.returned_home);

  MissionMetrics m;
  m.take(score);
  m.landmarks_reached = m.landmarks_total = 3;
  m.final_state = "DONE";
  m.duration_s = static_cast<double>(uav.state().t_ns) * 1e-9;
  ASSERT_TRUE(write_metrics_json((out / "metrics.json").string(), m, error)) << error;

  ReportData rd;
  rd.title = "scripted inspection of the receded pit wall";
  rd.path_m = path;
  rd.landmarks_m = landmarks;
  rd.d_view_m = prm.d_view_m;
  rd.gamma_h = gamma;
  std::vector<Eigen::Vector2d> toe, crest;
  for (double s = -70.0; s <= 70.0; s += 5.0) {
    toe.push_back(pit_wall_point(wall, s, recession_m(rec, wall, s, 0.0), 0.0).head<2>());
    crest.push_back(pit_wall_point(wall, s, pit_face_u(wall, 24.0) + recession_m(rec, wall, s, 24.0), 0.0).head<2>());
  }
  rd.top_view_outlines_xy = {toe, crest};
  rd.unroller = FaceUnroller(toe);
  rd.viewing_distance_series = distance_series;
  add_scored_captures(rd, *world, prm, detector.captures(), score, 0);
  rd.metrics = to_json(m);
  rd.events = {{0.0, "IDLE -> INSPECT: scripted start"}, {m.duration_s, "RETURN -> DONE: home"}};
  ASSERT_TRUE(write_report_html((out / "report.html").string(), rd, error)) << error;
  EXPECT_GT(std::filesystem::file_size(out / "flight.mcap"), 10000U);
}

}  // namespace
}  // namespace saflip::sim
