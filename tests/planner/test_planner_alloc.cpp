// DESIGN 6, 10: a whole planner cycle (filter + both indexes + horizon + mission + safety) makes
// no heap allocation and no page fault after start-up.
#include <gtest/gtest.h>

#include "saflip/core/planner.hpp"
#include "saflip/test/alloc_guard.hpp"
#include "saflip/test/synthetic_scan.hpp"

namespace saflip {
namespace {

using core::MissionState;
using Eigen::Vector3d;

// `rough_rock`: the defaults - face span, view pose held at d_view, floor rejection - which add
// nearest-point queries to every step and neighbour reads to the filter; otherwise the paper's rule.
void expect_cycles_allocation_free(bool rough_rock) {
  const test::SyntheticScanConfig cfg = test::layout_for_points(28'800);
  const std::vector<Eigen::Vector3f> scan_pts = test::make_lidar_scan(cfg);  // wall at x = 7 m
  core::PlannerParams params;
  params.view.d_view_m = 4.0;  // the synthetic wall is 7 m away
  params.safety.clearance_min_m = 1.5;
  params.view.horizon = 20;
  // The defaults: face span, distance at the reference and floor rejection on; without them, the
  // paper's step (and no floor rejection) - both paths under the guard.
  if (rough_rock) {
    params.view.face_span_m = 3.0;
  } else {
    params.view.rule = core::StepRule::kPaper;
    params.filter.floor_slope_max_rad = 0.0;
  }
  core::MissionRoute route;
  route.add(Vector3d(7, 3, 0));
  route.add(Vector3d(7, -3, 0));
  auto planner = std::make_unique<core::Planner>();
  ASSERT_TRUE(planner->init(params, route, cfg.rings * cfg.columns, cfg.rings));
  // The sensor is mounted 0.1 m above base_link and the vehicle flies at the origin.
  const core::ScanView scan{scan_pts, cfg.rings, cfg.columns,
                            core::make_transform(Vector3d(0, 0, 0.1), Eigen::Quaterniond::Identity())};
  const core::ViewPose vehicle{Vector3d(0, 0, -0.1), 0.0};
  ASSERT_TRUE(planner->mission().start(0, vehicle));
  auto input = [&](std::int64_t t, std::int64_t pose_t) {
    return core::MissionInput{t, vehicle, core::SensorTimes{t, t, pose_t}};
  };

  // Warm-up: every path once (first touch of buffers, lazy initialisation).
  ASSERT_EQ(planner->cycle(scan, input(1, 1)).state, MissionState::kTransit);
  ASSERT_EQ(planner->cycle(scan, input(1'000'000'000, 1)).state, MissionState::kHold);
  ASSERT_EQ(planner->cycle(scan, input(1'000'000'001, 1'000'000'001)).state, MissionState::kTransit);
  planner->mission().events().clear();

  test::AllocGuard guard;
  const MissionState a = planner->cycle(scan, input(2'000'000'000, 2'000'000'000)).state;
  const MissionState b = planner->cycle(scan, input(3'000'000'000, 2'000'000'000)).state;
  const MissionState c = planner->cycle(scan, input(3'000'000'001, 3'000'000'001)).state;
  const test::AllocStats stats = guard.stop();
  EXPECT_TRUE(test::no_alloc_no_fault(stats));
  EXPECT_EQ(a, MissionState::kTransit);
  EXPECT_EQ(b, MissionState::kHold);
  EXPECT_EQ(c, MissionState::kTransit);
  EXPECT_EQ(planner->mission().events().size(), 2U);  // stale sensor, resumed
  EXPECT_GT(planner->scan().kept_points(), 0U);
  EXPECT_LT(planner->scan().kept_points(), planner->scan().finite_points());
  if (rough_rock) {
    EXPECT_GT(planner->scan().floor_points(), 0U);  // the synthetic scan's ground, tested under the guard
  }
  EXPECT_EQ(planner->mission().horizon().size, 20U);
}

TEST(PlannerAlloc, GivenThePapersRule_WhenCyclingThroughTransitHoldAndResume_ThenNoAllocationNoFault) {
  expect_cycles_allocation_free(false);
}

TEST(
    PlannerAlloc,
    GivenTheDefaultsFaceSpanDistanceAtRefAndFloorRejection_WhenCyclingThroughTransitHoldAndResume_ThenNoAllocationNoFault) {
  expect_cycles_allocation_free(true);
}

}  // namespace
}  // namespace saflip
