// DESIGN 6, 10: a whole planner cycle (filter + both indexes + horizon + mission + safety) makes
// no heap allocation and no page fault after start-up.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "saflip/core/planner.hpp"
#include "saflip/test/alloc_guard.hpp"
#include "saflip/test/synthetic_scan.hpp"
#include "scene.hpp"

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

// A whole mission with the defaults over a bench - rows on two faces, the sweeps between them, the
// crest transition with its cut scan (Mission: surface_cut_z_m) - every cycle under the guard,
// start to DONE; the ideal vehicle lands on each reference. The same flight once before, unguarded,
// touches every buffer (start-up), as on board before take-off.
struct BenchFlight {
  MissionState state = MissionState::kTransit;
  int cycles = 0;
  int cut_cycles = 0;   // cycles that planned the next scan cut for a crest transition
  int turn_cycles = 0;  // cycles whose first step turned in place (an internal corner)
};

BenchFlight fly_bench(core::Planner& planner, const test::Scene& bench,
                      core::ViewPose vehicle = core::ViewPose{Vector3d(0, -10, 6), 0.0}) {
  BenchFlight f;
  const core::ScanView scan{bench.points, bench.rings, bench.columns, core::Transform::Identity()};
  planner.mission().reset();
  if (!planner.mission().start(0, vehicle)) {
    f.state = MissionState::kIdle;
    return f;
  }
  for (; f.cycles < 900 && f.state != MissionState::kDone && f.state != MissionState::kAbort; ++f.cycles) {
    const std::int64_t t = std::int64_t{f.cycles} * 100'000'000;
    const core::MissionOutput& out = planner.cycle(scan, core::MissionInput{t, vehicle, core::SensorTimes{t, t, t}});
    f.state = out.state;
    f.cut_cycles += std::isfinite(planner.mission().surface_cut_z_m()) ? 1 : 0;
    const core::Horizon& h = planner.mission().horizon();
    f.turn_cycles += h.size > 0 && h.steps[0].turned_in_place ? 1 : 0;
    planner.mission().events().clear();
    if (out.has_reference) {
      vehicle = out.reference;
    }
  }
  return f;
}

TEST(PlannerAlloc, GivenSweepsOverABenchCrest_WhenFlyingTheWholeMission_ThenNoAllocationNoFault) {
  const test::Scene bench = test::two_bench_faces();
  core::MissionRoute route;
  for (const Vector3d& w : {Vector3d(20, 0, 6), Vector3d(20, 40, 6), Vector3d(28, 40, 22), Vector3d(28, 0, 22)}) {
    route.add(w);
  }
  auto planner = std::make_unique<core::Planner>();
  ASSERT_TRUE(
      planner->init(core::PlannerParams{}, route, static_cast<std::uint32_t>(bench.points.size()), bench.rings));
  ASSERT_EQ(fly_bench(*planner, bench).state, MissionState::kDone);  // warm-up
  test::AllocGuard guard;
  const BenchFlight f = fly_bench(*planner, bench);
  const test::AllocStats stats = guard.stop();
  EXPECT_TRUE(test::no_alloc_no_fault(stats));
  EXPECT_EQ(f.state, MissionState::kDone) << "after " << f.cycles << " cycles";
  EXPECT_GT(f.cut_cycles, 10);  // the transition sweeps flew under the guard
}

TEST(PlannerAlloc, GivenAnInternalCorner_WhenTurningInPlaceInIt_ThenNoAllocationNoFault) {
  // Face A y = 0, face B x = 0; the filter's cone reaches ahead, the steps turn in place.
  const test::Scene corner = test::join(test::plane_y(0.0F, 0.0F, 80.0F, -10.0F, 10.0F, 0.5F),
                                        test::plane_x(0.0F, 0.0F, 80.0F, -10.0F, 10.0F, 0.5F));
  core::MissionRoute route;
  for (const Vector3d& w : {Vector3d(60, 0, 0), Vector3d(0, 0, 0), Vector3d(0, 60, 0)}) {
    route.add(w);
  }
  auto planner = std::make_unique<core::Planner>();
  ASSERT_TRUE(
      planner->init(core::PlannerParams{}, route, static_cast<std::uint32_t>(corner.points.size()), corner.rings));
  const core::ViewPose start{Vector3d(60, 20, 0), -std::numbers::pi / 2.0};
  ASSERT_EQ(fly_bench(*planner, corner, start).state, MissionState::kDone);  // warm-up
  test::AllocGuard guard;
  const BenchFlight f = fly_bench(*planner, corner, start);
  const test::AllocStats stats = guard.stop();
  EXPECT_TRUE(test::no_alloc_no_fault(stats));
  EXPECT_EQ(f.state, MissionState::kDone) << "after " << f.cycles << " cycles";
  EXPECT_GE(f.turn_cycles, 5);  // the turn flew under the guard
}

}  // namespace
}  // namespace saflip
