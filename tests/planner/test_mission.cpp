// DESIGN 4.4 and 4.5 in the loop: an ideal vehicle (it lands exactly on each reference) flies the
// whole planner cycle - scan processing, both indexes, horizon, mission, safety - over scenes built
// here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "saflip/core/planner.hpp"
#include "scene.hpp"

namespace saflip {
namespace {

using core::EventReason;
using core::MissionRoute;
using core::MissionState;
using core::Planner;
using core::PlannerParams;
using core::ViewPose;
using Eigen::Vector3d;

constexpr double kDeg = std::numbers::pi / 180.0;

MissionRoute route(std::initializer_list<Vector3d> w) {
  MissionRoute r;
  for (const Vector3d& p : w) {
    r.add(p);
  }
  return r;
}

void init(Planner& planner, const PlannerParams& params, const MissionRoute& r, const test::Scene& s) {
  ASSERT_TRUE(planner.init(params, r, static_cast<std::uint32_t>(s.points.size()), s.rings));
}

std::vector<EventReason> reasons(const test::Flight& f) {
  std::vector<EventReason> out;
  for (const auto& e : f.events) {
    out.push_back(e.reason);
  }
  return out;
}

// The landmarks of a 2-row inspection, drawn on the plane x = 20.
MissionRoute two_rows() {
  return route({Vector3d(20, 0, 0), Vector3d(20, 40, 0), Vector3d(20, 40, -10), Vector3d(20, 0, -10)});
}

TEST(Mission,
     GivenPlaneWallWithFourLandmarksOnTwoRows_WhenFlown_ThenSweepsOneVerticalSwitchLandmarksInOrderReturnDone) {
  const test::Scene wall = test::plane_x(20.0F, -30.0F, 60.0F, -22.0F, 12.0F, 0.5F);
  auto planner = std::make_unique<Planner>();
  init(*planner, PlannerParams{}, two_rows(), wall);
  const ViewPose start{Vector3d(0, -20, 0), 0.0};
  const test::Flight f = test::fly(*planner, wall, start, 200);

  ASSERT_EQ(f.final_state, MissionState::kDone) << "after " << f.cycles << " cycles";
  EXPECT_EQ(f.events.front().reason, EventReason::kStarted);
  EXPECT_EQ(f.events.back().reason, EventReason::kReturnComplete);
  EXPECT_EQ(test::count_events(f, EventReason::kFirstLandmarkReached), 1);
  EXPECT_EQ(test::count_events(f, EventReason::kLandmarkReached), 3);
  // Between the rows (10 m apart, d_vov = 3.31 m at d_view) the rise is split into the fewest odd
  // steps losing at most 0.01 of overlap, 3 of 3.33 m: 2 intermediate sweeps, so 3 vertical
  // switches (DESIGN 4.4, the boustrophedon).
  EXPECT_EQ(test::count_events(f, EventReason::kVerticalSwitch, MissionState::kInspect), 3);
  EXPECT_EQ(test::count_events(f, EventReason::kAllLandmarksReached), 1);
  EXPECT_EQ(test::count_events(f, EventReason::kNoSurface), 0);
  EXPECT_EQ(test::count_events(f, EventReason::kSafetyVeto), 0);
  // Landmarks in order: each landmark event names the next target, 1, 2, 3, then RETURN.
  std::vector<std::uint32_t> targets;
  for (const auto& e : f.events) {
    if (e.reason == EventReason::kFirstLandmarkReached || e.reason == EventReason::kLandmarkReached) {
      targets.push_back(e.landmark);
    }
  }
  EXPECT_EQ(targets, (std::vector<std::uint32_t>{1, 2, 3, 4}));
  // The vertical switch happens between W2 and W3 (target index 2).
  for (const auto& e : f.events) {
    if (e.reason == EventReason::kVerticalSwitch && e.state == MissionState::kInspect) {
      EXPECT_EQ(e.landmark, 2U);
    }
  }
  // The sweeps pass each landmark tangentially: some pose within half a step of each.
  const double half_step = 2.0 * std::tan(69.4 * kDeg / 2.0) * 20.0 * 0.2 / 2.0;
  for (std::uint32_t j = 0; j < 4; ++j) {
    const Vector3d w = two_rows().waypoints_map_m[j];
    double best = 1e9;
    for (const ViewPose& p : f.path) {
      best = std::min(best, std::hypot(p.p_map_m.y() - w.y(), p.p_map_m.z() - w.z()));
    }
    EXPECT_LE(best, half_step + 1e-6) << "landmark " << j;
  }
  // Viewing distance held on the plane, and the vehicle is back at the start.
  for (const double d : f.inspect_distance_m) {
    EXPECT_NEAR(d, 20.0, 0.1);
  }
  EXPECT_LE((f.path.back().p_map_m - start.p_map_m).norm(), PlannerParams{}.mission.return_tolerance_m);
}

// The heights at which the vehicle swept horizontally in INSPECT (a step along y), in order, and
// the sweeps' extent along y.
struct Sweeps {
  std::vector<double> z;
  double y_min = 1e9;
  double y_max = -1e9;
};
Sweeps sweeps_of(const test::Flight& f) {
  Sweeps s;
  for (std::size_t k = 0; k + 1 < f.path.size(); ++k) {
    const ViewPose& a = f.path[k];
    const ViewPose& b = f.path[k + 1];
    if (f.outputs[k].state != MissionState::kInspect || std::abs(b.p_map_m.y() - a.p_map_m.y()) < 1.0) {
      continue;
    }
    s.y_min = std::min(s.y_min, b.p_map_m.y());
    s.y_max = std::max(s.y_max, b.p_map_m.y());
    if (s.z.empty() || std::abs(b.p_map_m.z() - s.z.back()) > 0.5) {
      s.z.push_back(b.p_map_m.z());
    }
  }
  return s;
}

// A flight with the default parameters over `scene`, the ideal vehicle starting at `start`.
test::Flight fly_defaults(const test::Scene& scene, const MissionRoute& r, const ViewPose& start, int max_cycles) {
  auto planner = std::make_unique<Planner>();
  EXPECT_TRUE(planner->init(PlannerParams{}, r, static_cast<std::uint32_t>(scene.points.size()), scene.rings));
  return test::fly(*planner, scene, start, max_cycles);
}

TEST(Mission, GivenTwoRowsFarApart_WhenFlown_ThenSweepsBackAndForthOneVerticalStepApartOverTheRowsExtent) {
  const test::Scene wall = test::plane_x(20.0F, -30.0F, 60.0F, -30.0F, 12.0F, 0.5F);
  const MissionRoute r = route({Vector3d(20, 0, 0), Vector3d(20, 40, 0), Vector3d(20, 40, -17), Vector3d(20, 0, -17)});
  const test::Flight f = fly_defaults(wall, r, ViewPose{Vector3d(0, -20, 0), 0.0}, 400);
  ASSERT_EQ(f.final_state, MissionState::kDone);
  EXPECT_EQ(test::count_events(f, EventReason::kLandmarkReached), 3);  // the intermediate sweeps are not landmarks
  const Sweeps sweeps = sweeps_of(f);
  const std::vector<double>& sweep_z = sweeps.z;
  const double y_min = sweeps.y_min;
  const double y_max = sweeps.y_max;
  // 17 m in the fewest odd steps losing at most 0.01 of overlap against d_vov = 3.31 m: n = 5 of
  // 3.4 m (0.795), 4 intermediate sweeps, 6 in all, each pair overlapping by gamma_V within 0.05.
  const double footprint_m = 2.0 * std::tan(45.0 * kDeg / 2.0) * 20.0;
  ASSERT_EQ(sweep_z.size(), 6U);
  for (std::size_t k = 1; k < sweep_z.size(); ++k) {
    EXPECT_NEAR(sweep_z[k - 1] - sweep_z[k], 17.0 / 5.0, 0.3) << k;
    EXPECT_NEAR(1.0 - (sweep_z[k - 1] - sweep_z[k]) / footprint_m, 0.8, 0.05) << k;
  }
  // Every sweep spans the rows' extent, the landmarks bounding it (within a horizontal step).
  const double d_hov = 2.0 * std::tan(69.4 * kDeg / 2.0) * 20.0 * 0.2;
  EXPECT_LE(y_min, 0.0 + d_hov);
  EXPECT_GE(y_max, 40.0 - d_hov);
  EXPECT_GE(y_min, 0.0 - d_hov);
  EXPECT_LE(y_max, 40.0 + d_hov);
}

TEST(Mission, GivenRowsOnlyTwoAndAHalfStepsApart_WhenFlown_ThenTwoSweepsAreOneStepApartAndTheLastTakesTheRest) {
  // 8 m between the rows: the odd count is 3 climbs, and 3 even ones of 2.67 m overlapped 0.84
  // on every pair. Two climbs of d_vov and the 1.38 m left keep most pairs at gamma_V.
  const test::Scene wall = test::plane_x(20.0F, -30.0F, 60.0F, -22.0F, 12.0F, 0.5F);
  const MissionRoute r = route({Vector3d(20, 0, 0), Vector3d(20, 40, 0), Vector3d(20, 40, -8), Vector3d(20, 0, -8)});
  const test::Flight f = fly_defaults(wall, r, ViewPose{Vector3d(0, -20, 0), 0.0}, 400);
  ASSERT_EQ(f.final_state, MissionState::kDone);
  const std::vector<double> z = sweeps_of(f).z;
  const double d_vov = 2.0 * std::tan(45.0 * kDeg / 2.0) * 20.0 * 0.2;
  ASSERT_EQ(z.size(), 4U);
  EXPECT_NEAR(z[0] - z[1], d_vov, 0.3);
  EXPECT_NEAR(z[1] - z[2], d_vov, 0.3);
  EXPECT_NEAR(z[2] - z[3], 8.0 - 2.0 * d_vov, 0.3);
  EXPECT_NEAR(z[3], -8.0, 0.3);
}

TEST(Mission, GivenAFaceLeaningBack60Deg_WhenSweepingBetweenRows_ThenSweepsHoldTheirHeightsAndAreSpacedForTheLean) {
  // A level camera 20 m from a 60 deg face keeps gamma_V = 0.8 of its surface hits in an image
  // 2.09 m higher, not d_vov = 3.31 m (Mission::sweep_spacing_m: 2.71 m keeps 0.8 of its rows,
  // but the upper image, nearer the rock, sees less of each row). Rows 9.9 m apart (three d_vov):
  // the fewest odd count of 2.09 m climbs is 5, and 5 even climbs of 1.98 m are within 0.9 of it.
  const test::Scene face = test::leaning_x(20.0, 60.0, -30.0, 60.0, -30.0, 15.0, 0.5);
  const MissionRoute r =
      route({Vector3d(20, 0, 0), Vector3d(20, 40, 0), Vector3d(20, 40, -9.9), Vector3d(20, 0, -9.9)});
  const test::Flight f = fly_defaults(face, r, ViewPose{Vector3d(0, -20, 0), 0.0}, 400);
  ASSERT_EQ(f.final_state, MissionState::kDone) << "after " << f.cycles << " cycles";
  const std::vector<double> z = sweeps_of(f).z;
  ASSERT_EQ(z.size(), 6U);
  for (std::size_t k = 1; k < z.size(); ++k) {
    EXPECT_NEAR(z[k - 1] - z[k], 9.9 / 5.0, 0.2) << k;
  }
  EXPECT_NEAR(z[5], -9.9, 0.3);
  // Along each sweep the height is held (d_view along nu'_x alone would move it with every
  // distance correction on the leaning face).
  for (std::size_t k = 0; k + 1 < f.path.size(); ++k) {
    const ViewPose& a = f.path[k];
    const ViewPose& b = f.path[k + 1];
    if (f.outputs[k].state == MissionState::kInspect && std::abs(b.p_map_m.y() - a.p_map_m.y()) >= 1.0) {
      EXPECT_LT(std::abs(b.p_map_m.z() - a.p_map_m.z()), 0.3) << k;
    }
  }
  // d_view held; the first step after each climb starts up to 0.4 m short (the climb along nu_z
  // lands below its height and the sweep's first step slides back up to it).
  int within_0_2 = 0;
  for (const double d : f.inspect_distance_m) {
    EXPECT_NEAR(d, 20.0, 0.5);
    within_0_2 += std::abs(d - 20.0) <= 0.2 ? 1 : 0;
  }
  EXPECT_GE(within_0_2, static_cast<int>(f.inspect_distance_m.size()) * 8 / 10);
}

// The lowest reference of every INSPECT cycle that published view poses, in cycle order.
std::vector<double> inspect_view_lowest_z(const test::Flight& f) {
  std::vector<double> z;
  for (const core::MissionOutput& o : f.outputs) {
    if (o.state != MissionState::kInspect || !o.view_poses) {
      continue;
    }
    double lowest = o.references[0].p_map_m.z();
    for (std::uint32_t i = 1; i < o.reference_count; ++i) {
      lowest = std::min(lowest, o.references[i].p_map_m.z());
    }
    z.push_back(lowest);
  }
  return z;
}

TEST(Mission, GivenARowDrawn6mOverAFloor_WhenFlown_ThenViewPosesStayHighEnoughToKeepTheFloorAtDViewOrFarther) {
  // Floor z = 0 up to the wall x = 20: from 6 m, the bottom of a 45 deg image holds the floor at
  // 6 / sin(22.5 deg) = 15.7 m. The row is flown at d_view sin(beta/2) + 0.5 = 8.15 m instead, and
  // its landmarks count as reached there.
  const test::Scene site = test::join(test::plane_z(0.0F, -30.0F, 19.5F, -30.0F, 60.0F, 0.5F),
                                      test::plane_x(20.0F, -30.0F, 60.0F, 0.0F, 30.0F, 0.5F));
  const MissionRoute r = route({Vector3d(20, 0, 6), Vector3d(20, 40, 6)});
  const test::Flight f = fly_defaults(site, r, ViewPose{Vector3d(0, -10, 6), 0.0}, 300);
  ASSERT_EQ(f.final_state, MissionState::kDone) << "after " << f.cycles << " cycles";
  EXPECT_EQ(test::count_events(f, EventReason::kLandmarkReached), 1);
  const double lowest_m = 20.0 * std::sin(45.0 * kDeg / 2.0) + 0.5;
  const std::vector<double> z = inspect_view_lowest_z(f);
  for (std::size_t k = 0; k < z.size(); ++k) {
    EXPECT_GE(z[k], lowest_m - 1e-6) << k;
  }
  EXPECT_GT(z.size(), 5U);
  const Sweeps sweeps = sweeps_of(f);
  ASSERT_FALSE(sweeps.z.empty());
  EXPECT_NEAR(sweeps.z.front(), lowest_m, 0.3);
}

// The same row over a floor that only the bottom of the scan's cone reaches, as a tilted LiDAR
// sees a pit floor: a strip 17.8-19.5 m in front of the vehicle. From 6 m it lies 18.8 m away
// (near: the bound is set); from the bound's 8.15 m, 19.6 m (within d_view, no longer near).
// The bound holds while the floor is still seen within d_view: released there, the row sank back
// to 6 m, found the floor near again and climbed, over and over.
TEST(Mission, GivenAFloorSeenNearOnlyFromBelowTheBound_WhenFlown_ThenTheBoundHoldsAtItsHeight) {
  const test::Scene site = test::join(test::plane_z(0.0F, 17.8F, 19.5F, -30.0F, 60.0F, 0.5F),
                                      test::plane_x(20.0F, -30.0F, 60.0F, 0.0F, 30.0F, 0.5F));
  const MissionRoute r = route({Vector3d(20, 0, 6), Vector3d(20, 40, 6)});
  const test::Flight f = fly_defaults(site, r, ViewPose{Vector3d(0, -10, 6), 0.0}, 300);
  ASSERT_EQ(f.final_state, MissionState::kDone) << "after " << f.cycles << " cycles";
  const double lowest_m = 20.0 * std::sin(45.0 * kDeg / 2.0) + 0.5;
  const std::vector<double> z = inspect_view_lowest_z(f);
  bool bound_set = false;
  for (std::size_t k = 0; k < z.size(); ++k) {
    bound_set = bound_set || z[k] >= lowest_m - 1e-6;
    if (bound_set) {
      EXPECT_GE(z[k], lowest_m - 1e-6) << k;
    }
  }
  EXPECT_TRUE(bound_set);
  EXPECT_GT(z.size(), 5U);
}

// A bench: face x = 20 up to its crest at z = 12, an 8 m berm, the upper face x = 28 up to 30 m;
// rows on both faces. Below z_t = 12 + d_view sin(beta/2) = 19.65 m the sweeps hold d_view to the
// crest (x = 1.5 m at z_t), above it to the upper face (x = 8 m): the transition sweeps at z_t
// step from one to the other, each holding the upper face at least 0.9 as far as the last.
TEST(Mission, GivenRowsOnTwoBenchFaces_WhenSweepingOverTheCrest_ThenTransitionSweepsAtZtStepInTowardTheUpperFace) {
  const test::Scene bench = test::two_bench_faces();
  const MissionRoute r = route({Vector3d(20, 0, 6), Vector3d(20, 40, 6), Vector3d(28, 40, 22), Vector3d(28, 0, 22)});
  const test::Flight f = fly_defaults(bench, r, ViewPose{Vector3d(0, -10, 6), 0.0}, 900);
  ASSERT_EQ(f.final_state, MissionState::kDone) << "after " << f.cycles << " cycles";
  const double z_t = 12.0 + 20.0 * std::sin(45.0 * kDeg / 2.0);
  std::vector<double> x_at_zt;  // the x of each sweep flown at z_t, in order
  for (std::size_t k = 0; k + 1 < f.path.size(); ++k) {
    const ViewPose& a = f.path[k];
    const ViewPose& b = f.path[k + 1];
    if (f.outputs[k].state != MissionState::kInspect || std::abs(b.p_map_m.y() - a.p_map_m.y()) < 1.0 ||
        std::abs(b.p_map_m.z() - z_t) > 0.3) {
      continue;
    }
    if (x_at_zt.empty() || std::abs(b.p_map_m.x() - x_at_zt.back()) > 1.0) {
      x_at_zt.push_back(b.p_map_m.x());
    }
  }
  // From the crest-held standoff (the upper face 26.5 m away) to d_view in distance ratios of at
  // least 0.9: four transition sweeps, the first at 26.5 m right above the sweep below (at the
  // crest-held standoff the crest is the nearest in the image, so it flies at that sweep's
  // height, not at z_t), then 24.9, 23.1 and 21.5 m at z_t.
  ASSERT_GE(x_at_zt.size(), 2U);
  const double crest_held_x = 20.0 - std::sqrt(20.0 * 20.0 - (z_t - 12.0) * (z_t - 12.0));
  std::vector<double> to_face_m{28.0 - crest_held_x};
  for (const double x : x_at_zt) {
    to_face_m.push_back(28.0 - x);
  }
  to_face_m.push_back(20.0);
  for (std::size_t k = 1; k < to_face_m.size(); ++k) {
    EXPECT_LT(to_face_m[k], to_face_m[k - 1]) << k;  // in toward the upper face
    EXPECT_GE(to_face_m[k] / to_face_m[k - 1], 0.88) << k;
  }
  // Each transition sweep is a sweep of its own (a sweep event), so overlap pairs them.
  EXPECT_GE(test::count_events(f, EventReason::kHorizontalSweep, MissionState::kInspect), 7);
  // The first transition sweep holds the upper face where the sweep below stood: two sweeps (runs
  // of steps along y one way) at the crest-held standoff, below the upper face's.
  int crest_held_sweeps = 0;
  int last_dir = 0;
  for (std::size_t k = 0; k + 1 < f.path.size() && f.path[k + 1].p_map_m.x() < 7.9; ++k) {
    const ViewPose& a = f.path[k];
    const ViewPose& b = f.path[k + 1];
    const double dy = b.p_map_m.y() - a.p_map_m.y();
    if (f.outputs[k].state != MissionState::kInspect || std::abs(dy) < 1.0 || b.p_map_m.z() < 17.0) {
      continue;
    }
    const int dir = dy > 0.0 ? 1 : -1;
    if (dir != last_dir && std::abs(b.p_map_m.x() - crest_held_x) < 0.5) {
      ++crest_held_sweeps;
    }
    last_dir = dir;
  }
  EXPECT_EQ(crest_held_sweeps, 2);
}

TEST(Mission, GivenAPileOnTheBermSeenOnlyAtASweepsEnd_WhenTheClimbIsJudged_ThenTheTransitionStillStarts) {
  // A 2.6 m pile on the berm near y = 40, within d_view + 1 m of the vehicle only at the end of the
  // sweep below z_t. Judged on that one scan the berm was 14.6 m, z_t 22.25 m, and the climb to
  // the row at 22 m fell short of it: no transition, and the row joined the crest to the upper
  // face. The berm's height is the mean over the sweep.
  const test::Scene bench = test::join(test::two_bench_faces(), test::plane_z(14.6F, 20.6F, 21.4F, 38.0F, 41.0F, 0.2F));
  const MissionRoute r = route({Vector3d(20, 0, 6), Vector3d(20, 40, 6), Vector3d(28, 40, 22), Vector3d(28, 0, 22)});
  const test::Flight f = fly_defaults(bench, r, ViewPose{Vector3d(0, -10, 6), 0.0}, 1200);
  ASSERT_EQ(f.final_state, MissionState::kDone) << "after " << f.cycles << " cycles";
  // Transition sweeps stand between the crest-held standoff (x 1.2) and the upper face's (x 8).
  std::vector<double> standoffs_x;
  for (std::size_t k = 0; k + 1 < f.path.size() && f.path[k + 1].p_map_m.x() < 7.9; ++k) {
    const ViewPose& a = f.path[k];
    const ViewPose& b = f.path[k + 1];
    const bool sweep_step =
        f.outputs[k].state == MissionState::kInspect && std::abs(b.p_map_m.y() - a.p_map_m.y()) >= 1.0;
    if (sweep_step && b.p_map_m.x() > 2.5 &&
        (standoffs_x.empty() || std::abs(b.p_map_m.x() - standoffs_x.back()) > 1.0)) {
      standoffs_x.push_back(b.p_map_m.x());
    }
  }
  EXPECT_GE(standoffs_x.size(), 2U);
}

// The nearest point of `s` inside a level camera's frustum at `pose` (the default 69.4 x 45 deg),
// brute force: the viewing distance the simulator scores (DESIGN 7.1).
double nearest_in_image_m(const test::Scene& s, const ViewPose& pose) {
  const Vector3d ahead(std::cos(pose.yaw_rad), std::sin(pose.yaw_rad), 0.0);
  const Vector3d left(-ahead.y(), ahead.x(), 0.0);
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3f& pf : s.points) {
    const Vector3d r = pf.cast<double>() - pose.p_map_m;
    const double f = r.dot(ahead);
    if (!(f > 0.0) || std::abs(r.dot(left)) > f * std::tan(69.4 * kDeg / 2.0) ||
        std::abs(r.z()) > f * std::tan(45.0 * kDeg / 2.0)) {
      continue;
    }
    best = std::min(best, r.norm());
  }
  return best;
}

TEST(Mission, GivenABermBehindARoundedCrestEdge_WhenTransitionSweepsFly_ThenTheirImagesMeetTheBermAtDView) {
  // The crest's edge (1 m, 0.8 m below the berm) is all the floor the sweeps below see within
  // d_view + 1 m, so z_t from it is 0.8 m low and the image bottom would meet the berm 18 m
  // away. The transition sweeps fly at the height from which the berm itself is d_view away.
  const test::Scene bench = test::join(test::join(test::join(test::plane_x(20.0F, -30.0F, 70.0F, -10.0F, 11.2F, 0.5F),
                                                             test::plane_z(11.2F, 20.5F, 21.5F, -30.0F, 70.0F, 0.5F)),
                                                  test::plane_z(12.0F, 22.0F, 27.5F, -30.0F, 70.0F, 0.25F)),
                                       test::plane_x(28.0F, -30.0F, 70.0F, 12.0F, 30.0F, 0.5F));
  const MissionRoute r = route({Vector3d(20, 0, 6), Vector3d(20, 40, 6), Vector3d(28, 40, 22), Vector3d(28, 0, 22)});
  const test::Flight f = fly_defaults(bench, r, ViewPose{Vector3d(0, -10, 6), 0.0}, 1200);
  ASSERT_EQ(f.final_state, MissionState::kDone) << "after " << f.cycles << " cycles";
  int steps = 0;
  for (std::size_t k = 0; k + 1 < f.path.size() && f.path[k + 1].p_map_m.x() < 7.9; ++k) {
    const ViewPose& a = f.path[k];
    const ViewPose& b = f.path[k + 1];
    // Sweep steps out from the crest-held standoff (x 0.5-1.5), at and above z_t, before the
    // vehicle first stands at the upper face's (x = 8): the transition's. The upper face is farther
    // than d_view there, and the berm the nearest surface in the image.
    const bool transition_sweep = f.outputs[k].state == MissionState::kInspect &&
                                  std::abs(b.p_map_m.y() - a.p_map_m.y()) >= 1.0 && b.p_map_m.z() > 18.0;
    if (!transition_sweep) {
      continue;
    }
    ++steps;
    EXPECT_NEAR(nearest_in_image_m(bench, b), 20.0, 0.25)
        << "x " << b.p_map_m.x() << " y " << b.p_map_m.y() << " z " << b.p_map_m.z();
  }
  EXPECT_GE(steps, 20);  // four transition sweeps
}

TEST(Mission, GivenWallReceded10mFromTheLandmarks_WhenFlown_ThenViewingDistanceIsStillDView) {
  // Landmarks drawn on x = 20 (old model); the face is now at x = 30.
  const test::Scene wall = test::plane_x(30.0F, -30.0F, 60.0F, -22.0F, 12.0F, 0.5F);
  auto planner = std::make_unique<Planner>();
  init(*planner, PlannerParams{}, two_rows(), wall);
  const test::Flight f = test::fly(*planner, wall, ViewPose{Vector3d(0, -20, 0), 0.0}, 200);
  ASSERT_EQ(f.final_state, MissionState::kDone);
  EXPECT_EQ(test::count_events(f, EventReason::kLandmarkReached), 3);
  ASSERT_GT(f.inspect_distance_m.size(), 10U);
  for (const double d : f.inspect_distance_m) {
    EXPECT_NEAR(d, 20.0, 0.1);
  }
  // The inspection flew at x = 10, 20 m from the face - not at the landmarks' old stand-off x = 0.
  for (const auto& out : f.outputs) {
    if (out.state == MissionState::kInspect) {
      EXPECT_NEAR(out.reference.p_map_m.x(), 10.0, 0.1);
    }
  }
}

TEST(Mission, GivenExternalCorner_WhenTheSecondLandmarkIsOnTheOtherFace_ThenTheVehicleTurnsTheCornerAndReturns) {
  // Rock fills x >= 0, y >= 0; face A x = 0, face B y = 0.
  const test::Scene corner = test::join(test::plane_x(0.0F, 0.0F, 80.0F, -10.0F, 10.0F, 0.5F),
                                        test::plane_y(0.0F, 0.0F, 80.0F, -10.0F, 10.0F, 0.5F));
  // Without a face span and with a narrow one (below: the defaults, a 20 m span).
  for (const double span_m : {0.0, 8.0}) {
    PlannerParams pp;
    pp.view.face_span_m = span_m;
    auto pl = std::make_unique<Planner>();
    init(*pl, pp, route({Vector3d(0, 20, 0), Vector3d(30, 0, 0)}), corner);
    EXPECT_EQ(test::fly(*pl, corner, ViewPose{Vector3d(-20, 30, 0), 0.0}, 200).final_state, MissionState::kDone)
        << span_m;
  }
  auto planner = std::make_unique<Planner>();
  init(*planner, PlannerParams{}, route({Vector3d(0, 20, 0), Vector3d(30, 0, 0)}), corner);
  const test::Flight f = test::fly(*planner, corner, ViewPose{Vector3d(-20, 30, 0), 0.0}, 200);
  ASSERT_EQ(f.final_state, MissionState::kDone);
  EXPECT_EQ(test::count_events(f, EventReason::kFirstLandmarkReached), 1);
  EXPECT_EQ(test::count_events(f, EventReason::kLandmarkReached), 1);
  // Where W2 was reached the vehicle faced face B from 20 m.
  bool checked = false;
  for (std::size_t k = 0; k < f.outputs.size(); ++k) {
    if (f.outputs[k].state == MissionState::kReturn && k > 0 && f.outputs[k - 1].state == MissionState::kInspect) {
      const ViewPose& at = f.path[k];
      EXPECT_NEAR(at.yaw_rad, 90.0 * kDeg, 2.0 * kDeg);
      EXPECT_NEAR(at.p_map_m.y(), -20.0, 0.1);
      EXPECT_NEAR(at.p_map_m.x(), 30.0, 3.0);
      checked = true;
    }
  }
  EXPECT_TRUE(checked);
  for (const ViewPose& p : f.path) {  // never inside the rock, never closer than clearance
    EXPECT_FALSE(p.p_map_m.x() > -5.0 && p.p_map_m.y() > -5.0) << p.p_map_m.transpose();
  }
}

TEST(Mission, GivenAnInternalCorner_WhenSweepingIntoIt_ThenTheVehicleTurnsAtDViewFromBothFacesAStepAtATime) {
  // Rock fills x <= 0 and y <= 0: face A y = 0 (x 0..80), face B x = 0 (y 0..80), the corner at
  // the origin. The route marks the corner itself. Face B lies square to face A, outside the
  // camera's cone until the vehicle is nearer to it than d_view.
  const test::Scene corner = test::join(test::plane_y(0.0F, 0.0F, 80.0F, -10.0F, 10.0F, 0.5F),
                                        test::plane_x(0.0F, 0.0F, 80.0F, -10.0F, 10.0F, 0.5F));
  const PlannerParams p;
  auto planner = std::make_unique<Planner>();
  init(*planner, p, route({Vector3d(60, 0, 0), Vector3d(0, 0, 0), Vector3d(0, 60, 0)}), corner);
  const test::Flight f = test::fly(*planner, corner, ViewPose{Vector3d(60, 20, 0), -90.0 * kDeg}, 300);
  ASSERT_EQ(f.final_state, MissionState::kDone);
  EXPECT_EQ(test::count_events(f, EventReason::kSafetyVeto), 0);
  EXPECT_EQ(test::count_events(f, EventReason::kLandmarkReached), 2);
  const double d_hov_m = core::horizontal_step_m(p.view, p.view.d_view_m);
  int turning = 0;
  double yaw_seen_rad = -90.0 * kDeg;
  for (std::size_t k = 1; k < f.path.size(); ++k) {
    if (f.outputs[k - 1].state != MissionState::kInspect) {
      continue;
    }
    const ViewPose& a = f.path[k - 1];
    const ViewPose& b = f.path[k];
    // Never nearer to either face than d_view (less the distance the last step holds).
    EXPECT_GT(b.p_map_m.x(), 19.5) << k;
    EXPECT_GT(b.p_map_m.y(), 19.5) << k;
    // Each view pose moves the image by at most a step and a half across: no turn of a step's
    // translation and the face's 90 deg at once.
    const double turn_rad = std::abs(core::wrap_pi(b.yaw_rad - a.yaw_rad));
    const double moved_m = (b.p_map_m - a.p_map_m).norm();
    EXPECT_LE(moved_m + p.view.d_view_m * std::sin(turn_rad), 1.5 * d_hov_m + 0.05) << k;
    if (turn_rad > 2.0 * kDeg) {
      ++turning;  // at the corner, where the vehicle is d_view from both faces
      EXPECT_LT((b.p_map_m - Vector3d(20, 20, 0)).norm(), 8.0) << k;
    }
    yaw_seen_rad = b.yaw_rad;
  }
  // -90 -> 180 deg a little at a time: 90 deg turns the image by 20 m, 3.6 steps.
  EXPECT_GE(turning, 5);
  EXPECT_NEAR(std::abs(core::wrap_pi(yaw_seen_rad - 180.0 * kDeg)), 0.0, 3.0 * kDeg);
}

// A wall with a 30 m gap in front of the vehicle; range_max keeps the gap's edges (25 m away)
// out of the surface of interest.
test::Scene gap_wall() {
  return test::join(test::plane_x(20.0F, -60.0F, -15.0F, -10.0F, 10.0F, 0.5F),
                    test::plane_x(20.0F, 15.0F, 60.0F, -10.0F, 10.0F, 0.5F));
}
PlannerParams gap_params(core::NoSurfaceAction action) {
  PlannerParams p;
  p.filter.range_max_m = 24.0;
  p.mission.on_no_surface = action;
  p.safety.hold_timeout_ns = 2'000'000'000;  // 20 cycles
  return p;
}

TEST(Mission, GivenGapAndOnNoSurfaceReturn_WhenNoSurfaceIsSeen_ThenHoldThenReturnThenDone) {
  const test::Scene s = gap_wall();
  auto planner = std::make_unique<Planner>();
  init(*planner, gap_params(core::NoSurfaceAction::kReturn), route({Vector3d(20, 40, 0)}), s);
  const test::Flight f = test::fly(*planner, s, ViewPose{Vector3d(0, 0, 0), 0.0}, 50);
  EXPECT_EQ(reasons(f), (std::vector<EventReason>{EventReason::kStarted, EventReason::kNoSurface,
                                                  EventReason::kNoSurfaceReturn, EventReason::kReturnComplete}));
  EXPECT_EQ(f.final_state, MissionState::kDone);
  EXPECT_EQ(f.outputs[0].state, MissionState::kHold);
  EXPECT_EQ(f.outputs[0].surface, core::StepStatus::kNoSurface);
  EXPECT_TRUE(f.outputs[0].has_reference);  // hover in place
  EXPECT_EQ(f.outputs[0].reference.p_map_m, Vector3d::Zero());
}

const test::Scene* gap_then_filled(int cycle) {
  static const test::Scene gap = gap_wall();
  static const test::Scene filled = test::plane_x(20.0F, -60.0F, 60.0F, -10.0F, 10.0F, 0.5F);
  return cycle < 5 ? &gap : &filled;
}

TEST(Mission, GivenGapAndHoldThenResume_WhenTheSurfaceComesBack_ThenTheMissionResumes) {
  const test::Scene& s = *gap_then_filled(0);
  auto planner = std::make_unique<Planner>();
  // Sized for the larger scene: a scan over capacity is refused (and counted) as no surface.
  init(*planner, gap_params(core::NoSurfaceAction::kHoldThenResume), route({Vector3d(20, 40, 0)}), *gap_then_filled(5));
  const test::Flight f = test::fly(*planner, s, ViewPose{Vector3d(0, 0, 0), 0.0}, 100, gap_then_filled);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(f.outputs[static_cast<std::size_t>(k)].state, MissionState::kHold) << k;
  }
  EXPECT_EQ(f.outputs[5].state, MissionState::kTransit)
      << core::to_string(f.outputs[5].verdict.reason) << " " << core::to_string(f.outputs[5].surface);
  const auto r = reasons(f);
  ASSERT_GE(r.size(), 3U);
  EXPECT_EQ(r[1], EventReason::kNoSurface);
  EXPECT_EQ(r[2], EventReason::kResumed);
  EXPECT_EQ(f.events[2].t_ns, 5 * test::kCycle_ns);
  EXPECT_EQ(f.final_state, MissionState::kDone);
  EXPECT_EQ(test::count_events(f, EventReason::kHoldTimeout), 0);
  EXPECT_EQ(planner->refused_scans(), 0U);
}

TEST(Mission, GivenGapAndHoldThenResume_WhenTheSurfaceNeverComesBack_ThenReturnAfterHoldTimeout) {
  const test::Scene s = gap_wall();
  auto planner = std::make_unique<Planner>();
  init(*planner, gap_params(core::NoSurfaceAction::kHoldThenResume), route({Vector3d(20, 40, 0)}), s);
  const test::Flight f = test::fly(*planner, s, ViewPose{Vector3d(0, 0, 0), 0.0}, 50);
  EXPECT_EQ(reasons(f), (std::vector<EventReason>{EventReason::kStarted, EventReason::kNoSurface,
                                                  EventReason::kHoldTimeout, EventReason::kReturnComplete}));
  EXPECT_EQ(f.events[2].t_ns, 20 * test::kCycle_ns);  // hold_timeout = 2 s after the hold began
}

TEST(Mission, GivenAPoleBehindTheVehicleNearTheSweep_WhenPlanning_ThenClearanceVetoHoldsWithTheReason) {
  // The pole is outside the view cone (behind), so the planner does not see it as surface; safety
  // checks every scan point and refuses the horizon that passes within 5 m of it.
  const test::Scene s = test::join(test::plane_x(20.0F, -40.0F, 80.0F, -10.0F, 10.0F, 0.5F),
                                   test::pole(-3.0F, 5.0F, -10.0F, 10.0F, 0.5F));
  auto planner = std::make_unique<Planner>();
  PlannerParams p;
  init(*planner, p, route({Vector3d(20, 40, 0)}), s);
  const test::Flight f = test::fly(*planner, s, ViewPose{Vector3d(0, -20, 0), 0.0}, 3);
  ASSERT_GE(f.outputs.size(), 1U);
  const core::MissionOutput& out = f.outputs[0];
  EXPECT_EQ(out.state, MissionState::kHold);
  EXPECT_EQ(out.verdict.reason, core::VetoReason::kClearance);
  EXPECT_EQ(out.verdict.step, 3U);  // the 4th reference, y ~ 2.2, is 4.1 m from the pole
  ASSERT_GE(f.events.size(), 2U);
  EXPECT_EQ(f.events[1].reason, EventReason::kSafetyVeto);
  EXPECT_EQ(f.events[1].veto, core::VetoReason::kClearance);
  EXPECT_EQ(out.reference.p_map_m, Vector3d(0, -20, 0));  // holds; nothing flown toward the pole
  // The same scene without the pole flies.
  const test::Scene no_pole = test::plane_x(20.0F, -40.0F, 80.0F, -10.0F, 10.0F, 0.5F);
  auto clean = std::make_unique<Planner>();
  init(*clean, p, route({Vector3d(20, 40, 0)}), no_pole);
  EXPECT_EQ(test::fly(*clean, no_pole, ViewPose{Vector3d(0, -20, 0), 0.0}, 1).outputs[0].state, MissionState::kTransit);
}

TEST(Mission, GivenStalePose_WhenPlanning_ThenHoldThenResumeWhenFreshThenReturnAfterTimeout) {
  const test::Scene s = test::plane_x(20.0F, -40.0F, 80.0F, -10.0F, 10.0F, 0.5F);
  auto planner = std::make_unique<Planner>();
  init(*planner, PlannerParams{}, route({Vector3d(20, 40, 0)}), s);
  const ViewPose start{Vector3d(0, -20, 0), 0.0};
  ASSERT_TRUE(planner->mission().start(0, start));
  core::ScanView scan{s.points, s.rings, s.columns, core::Transform::Identity()};
  auto cycle = [&](std::int64_t t, std::int64_t pose_t) {
    return planner->cycle(scan, core::MissionInput{t, start, core::SensorTimes{t, t, pose_t}});
  };
  EXPECT_EQ(cycle(1'000'000'000, 1'000'000'000).state, MissionState::kTransit);
  const core::MissionOutput& stale = cycle(1'500'000'000, 1'000'000'000);
  EXPECT_EQ(stale.state, MissionState::kHold);
  EXPECT_EQ(stale.stale, core::StaleSensor::kPose);
  EXPECT_EQ(planner->mission().events().events().back().reason, EventReason::kStaleSensor);
  EXPECT_EQ(planner->mission().events().events().back().stale, core::StaleSensor::kPose);
  EXPECT_EQ(cycle(1'600'000'000, 1'600'000'000).state, MissionState::kTransit);
  EXPECT_EQ(planner->mission().events().events().back().reason, EventReason::kResumed);
  EXPECT_EQ(cycle(2'000'000'000, 1'600'000'000).state, MissionState::kHold);
  EXPECT_EQ(cycle(11'900'000'000, 1'600'000'000).state, MissionState::kHold);  // 9.9 s of 10
  EXPECT_EQ(cycle(12'000'000'000, 1'600'000'000).state, MissionState::kDone);  // RETURN, already home
  const auto ev = planner->mission().events().events();
  EXPECT_EQ(ev[ev.size() - 2].reason, EventReason::kHoldTimeout);
}

TEST(Mission, GivenOperatorAbort_WhenPlanning_ThenAbortAndNoReference) {
  const test::Scene s = test::plane_x(20.0F, -40.0F, 80.0F, -10.0F, 10.0F, 0.5F);
  auto planner = std::make_unique<Planner>();
  init(*planner, PlannerParams{}, route({Vector3d(20, 40, 0)}), s);
  ASSERT_TRUE(planner->mission().start(0, ViewPose{}));
  planner->mission().abort(5);
  const core::MissionOutput& out = planner->cycle(core::ScanView{s.points, s.rings, s.columns, {}},
                                                  core::MissionInput{6, ViewPose{}, core::SensorTimes{6, 6, 6}});
  EXPECT_EQ(out.state, MissionState::kAbort);
  EXPECT_FALSE(out.has_reference);
  EXPECT_EQ(planner->mission().events().events().back().reason, EventReason::kOperatorAbort);
  EXPECT_FALSE(planner->mission().start(7, ViewPose{}));  // not from ABORT
}

TEST(Mission, GivenEmptyRouteOrBadParameters_WhenInit_ThenRefused) {
  auto m = std::make_unique<core::Mission>();
  EXPECT_FALSE(m->init(MissionRoute{}, PlannerParams{}));
  PlannerParams bad;
  bad.view.d_view_m = 4.0;  // <= clearance_min 5
  EXPECT_FALSE(m->init(route({Vector3d(1, 2, 3)}), bad));
  EXPECT_FALSE(m->start(0, ViewPose{}));
  EXPECT_TRUE(m->init(route({Vector3d(1, 2, 3)}), PlannerParams{}));
}

TEST(EventBuffer, GivenAFullBuffer_WhenPushing_ThenTheEventIsDroppedAndCounted) {
  auto b = std::make_unique<core::EventBuffer>();
  for (std::uint32_t i = 0; i < core::EventBuffer::kCapacity; ++i) {
    ASSERT_TRUE(b->push(core::MissionEvent{}));
  }
  EXPECT_FALSE(b->push(core::MissionEvent{}));
  EXPECT_EQ(b->dropped(), 1U);
  b->clear();
  EXPECT_TRUE(b->push(core::MissionEvent{}));
}

}  // namespace
}  // namespace saflip
