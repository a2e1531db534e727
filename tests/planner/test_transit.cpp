// Issue 14 section 3, DESIGN 4.4: TRANSIT from a take-off point 100 m or more from the face -
// climb, fly straight to the first landmark's view pose with safety checking every reference, then
// the surface-relative approach and INSPECT. A path the geofence or clearance forbids holds with
// the reason.
#include <gtest/gtest.h>

#include <cmath>

#include "saflip/core/planner.hpp"
#include "scene.hpp"

namespace saflip {
namespace {

using core::EventReason;
using core::MissionState;
using core::Planner;
using core::PlannerParams;
using core::ViewPose;
using Eigen::Vector3d;

// A face x = 20 standing on flat ground z = -22 that reaches back 130 m to the take-off point.
const test::Scene& site() {
  static const test::Scene s = test::join(test::plane_z(-22.0F, -130.0F, 19.5F, -40.0F, 60.0F, 0.5F),
                                          test::plane_x(20.0F, -40.0F, 60.0F, -22.0F, 12.0F, 0.5F));
  return s;
}

core::MissionRoute two_landmarks() {
  core::MissionRoute r;
  r.add(Vector3d(20, 0, 0));
  r.add(Vector3d(20, 40, 0));
  return r;
}

std::unique_ptr<Planner> make_planner(const PlannerParams& params) {
  auto planner = std::make_unique<Planner>();
  EXPECT_TRUE(planner->init(params, two_landmarks(), static_cast<std::uint32_t>(site().points.size()), site().rings));
  return planner;
}

TEST(Transit, GivenTakeOff120mFromTheFaceLowOverTheGround_WhenFlown_ThenClimbsFliesToTheViewPoseInspectsAndReturns) {
  auto planner = make_planner(PlannerParams{});
  // Hovering 6 m above the ground (just lifted off: RETURN comes back here, clear of the ground;
  // landing is the autopilot's), 120 m from the face, facing away from it.
  const ViewPose start{Vector3d(-100, 5, -16), 3.0};
  const test::Flight f = test::fly(*planner, site(), start, 600);
  ASSERT_EQ(f.final_state, MissionState::kDone) << "after " << f.cycles << " cycles";
  EXPECT_EQ(test::count_events(f, EventReason::kSafetyVeto), 0);
  EXPECT_EQ(test::count_events(f, EventReason::kNoSurface), 0);
  EXPECT_EQ(test::count_events(f, EventReason::kFirstLandmarkReached), 1);
  EXPECT_EQ(test::count_events(f, EventReason::kLandmarkReached), 1);
  // Climbed first: no horizontal motion until level with W_1's height.
  bool climbed = false;
  for (std::size_t k = 1; k < f.path.size() && !climbed; ++k) {
    const Vector3d& p = f.path[k].p_map_m;
    climbed = p.z() >= -0.5;
    if (!climbed) {
      EXPECT_NEAR(p.x(), -100.0, 1e-9);
      EXPECT_NEAR(p.y(), 5.0, 1e-9);
    }
  }
  EXPECT_TRUE(climbed);
  // Every step within step_max, and never nearer the face than d_view - clearance.
  for (std::size_t k = 1; k < f.path.size(); ++k) {
    EXPECT_LE((f.path[k].p_map_m - f.path[k - 1].p_map_m).norm(), PlannerParams{}.safety.step_max_m + 1e-9);
    EXPECT_LE(f.path[k].p_map_m.x(), 20.0 - PlannerParams{}.safety.clearance_min_m);
  }
  // The approach ends within reach (d_view + step_max/2): the first view step in INSPECT corrects
  // what is left, and the inspection holds d_view.
  ASSERT_GT(f.inspect_distance_m.size(), 2U);
  EXPECT_LE(f.inspect_distance_m[0], 20.0 + 0.5 * PlannerParams{}.safety.step_max_m);
  for (std::size_t k = 1; k < f.inspect_distance_m.size(); ++k) {
    EXPECT_NEAR(f.inspect_distance_m[k], 20.0, 0.1) << k;
  }
  EXPECT_LE((f.path.back().p_map_m - start.p_map_m).norm(), PlannerParams{}.mission.return_tolerance_m);
  // The straight legs far from the face are no view poses (no image is taken there); every
  // reference of INSPECT is.
  int legs = 0;
  int inspect = 0;
  for (std::size_t k = 0; k < f.outputs.size(); ++k) {
    const core::MissionOutput& o = f.outputs[k];
    if (!o.has_reference) {
      continue;
    }
    if (o.state == MissionState::kTransit && f.path[k].p_map_m.x() < -10.0) {
      EXPECT_FALSE(o.view_poses) << k;
      ++legs;
    } else if (o.state == MissionState::kInspect) {
      EXPECT_TRUE(o.view_poses) << k;
      ++inspect;
    }
  }
  EXPECT_GT(legs, 5);
  EXPECT_GT(inspect, 5);
}

TEST(Transit, GivenAGeofenceThatExcludesTheWay_WhenFlown_ThenHoldsWithOutsideGeofenceNeverFliesThrough) {
  PlannerParams params;
  // The fence holds the take-off area and the face, but not the ground between them.
  params.safety.geofence.vertex_count = 4;
  params.safety.geofence.vertices_map_m = {Eigen::Vector2d(-110, -40), Eigen::Vector2d(-60, -40),
                                           Eigen::Vector2d(-60, 60), Eigen::Vector2d(-110, 60)};
  params.safety.geofence.z_min_m = -21.0;
  params.safety.geofence.z_max_m = 30.0;
  auto planner = make_planner(params);
  const ViewPose start{Vector3d(-100, 5, -20), 0.0};
  const test::Flight f = test::fly(*planner, site(), start, 200);
  EXPECT_NE(f.final_state, MissionState::kInspect);
  EXPECT_EQ(test::count_events(f, EventReason::kFirstLandmarkReached), 0);
  ASSERT_GE(test::count_events(f, EventReason::kSafetyVeto), 1);
  bool saw_geofence = false;
  for (const auto& e : f.events) {
    if (e.reason == EventReason::kSafetyVeto) {
      saw_geofence = saw_geofence || e.veto == core::VetoReason::kOutsideGeofence;
    }
  }
  EXPECT_TRUE(saw_geofence);
  for (const ViewPose& p : f.path) {
    EXPECT_TRUE(params.safety.geofence.contains(p.p_map_m)) << p.p_map_m.transpose();
  }
}

TEST(Transit, GivenRisingGroundUnderTheWay_WhenFlyingStraight_ThenClearanceVetoesAndHolds) {
  // A plateau 4 m under the straight leg, 40 to 60 m out: flat, so not surface (floor rejection),
  // but closer than clearance_min (5 m) - safety checks every scan point.
  const test::Scene blocked = test::join(site(), test::plane_z(-4.0F, -60.0F, -40.0F, -40.0F, 60.0F, 0.5F));
  auto planner = std::make_unique<Planner>();
  ASSERT_TRUE(planner->init(PlannerParams{}, two_landmarks(), static_cast<std::uint32_t>(blocked.points.size()),
                            blocked.rings));
  const ViewPose start{Vector3d(-100, 5, -20), 0.0};
  const test::Flight f = test::fly(*planner, blocked, start, 90);  // within the hold timeout
  EXPECT_EQ(f.final_state, MissionState::kHold);
  EXPECT_EQ(test::count_events(f, EventReason::kFirstLandmarkReached), 0);
  bool saw_clearance = false;
  for (const auto& e : f.events) {
    saw_clearance = saw_clearance || (e.reason == EventReason::kSafetyVeto && e.veto == core::VetoReason::kClearance);
  }
  EXPECT_TRUE(saw_clearance);
  for (const ViewPose& p : f.path) {
    const bool over_plateau = p.p_map_m.x() > -60.0 - 5.0 && p.p_map_m.x() < -40.0 + 5.0;
    EXPECT_TRUE(!over_plateau || p.p_map_m.z() >= -4.0 + PlannerParams{}.safety.clearance_min_m)
        << p.p_map_m.transpose();
  }
}

TEST(
    Transit,
    GivenAStartBelowTheRowsAndNoGroundInTheScan_WhenFlown_ThenNoReferenceSinksBelowTheLowestLandmarkUntilOverTheStart) {
  // The LiDAR does not see the ground under the vehicle, so the scan here has none: only the face.
  // The return used to sink along the face toward the start's height (16 m below the row) and fly
  // home straight from there, where the clearance check had nothing to refuse (issue 14: a run
  // flew 100 m back at 4.9 m over unseen ground). Now it stays at the lowest landmark's height
  // until over the start and comes down the column it climbed through.
  const test::Scene face = test::plane_x(20.0F, -40.0F, 60.0F, -22.0F, 12.0F, 0.5F);
  auto planner = std::make_unique<Planner>();
  ASSERT_TRUE(
      planner->init(PlannerParams{}, two_landmarks(), static_cast<std::uint32_t>(face.points.size()), face.rings));
  const ViewPose start{Vector3d(-100, 5, -16), 0.0};
  const test::Flight f = test::fly(*planner, face, start, 600);
  ASSERT_EQ(f.final_state, MissionState::kDone) << "after " << f.cycles << " cycles";
  EXPECT_EQ(test::count_events(f, EventReason::kLandmarkReached), 1);
  const double tolerance_m = PlannerParams{}.mission.return_tolerance_m;
  bool climbed = false;
  for (const ViewPose& p : f.path) {
    const double from_start_m = std::hypot(p.p_map_m.x() - start.p_map_m.x(), p.p_map_m.y() - start.p_map_m.y());
    climbed = climbed || p.p_map_m.z() >= -1e-6;
    if (climbed && from_start_m > tolerance_m) {
      EXPECT_GE(p.p_map_m.z(), -1e-6) << p.p_map_m.transpose();
    }
  }
  EXPECT_TRUE(climbed);
  for (const core::MissionOutput& o : f.outputs) {
    for (std::uint32_t k = 0; o.state == MissionState::kInspect && k < o.reference_count; ++k) {
      EXPECT_GE(o.references[k].p_map_m.z(), -1e-6) << k;
    }
  }
  EXPECT_LE((f.path.back().p_map_m - start.p_map_m).norm(), tolerance_m);
}

}  // namespace
}  // namespace saflip
