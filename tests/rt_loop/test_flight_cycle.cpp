// The flight software's cycle over HAL interfaces (DESIGN 6): it flies a whole mission with an
// ideal vehicle, holds on a stale sensor, and allocates nothing per cycle after start-up. The
// HAL devices here are test doubles: a LiDAR that ray-casts a plane wall from the vehicle's pose,
// an IMU that can fall silent, and an autopilot that lands exactly on each reference.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "cycle_fakes.hpp"
#include "saflip/rt/flight_cycle.hpp"
#include "saflip/test/alloc_guard.hpp"

namespace {

using saflip::core::MissionState;
using saflip::core::ViewPose;
using saflip::test::IdealVehicle;
using saflip::test::kWallX;
using saflip::test::SteadyImu;
using saflip::test::WallLidar;

struct Rig {
  Rig() : vehicle(ViewPose{{0.0, 0.0, 10.0}, 0.0}), lidar(vehicle) {
    route.add({kWallX, 0.0, 10.0});
    route.add({kWallX, 60.0, 10.0});
    route.add({kWallX, 60.0, 30.0});
    io = {&lidar, &imu, &vehicle, &vehicle, telemetry.get(), events.get()};
  }
  bool init() { return cycle.init(saflip::rt::CycleConfig{}, params, route, io); }
  void step() {
    t_ns += 20'000'000;  // 50 Hz
    vehicle.now_ns = t_ns;
    cycle.step(t_ns);
  }
  std::vector<saflip::core::MissionEvent> drain_events() {
    std::vector<saflip::core::MissionEvent> out;
    saflip::core::MissionEvent e;
    while (events->try_pop(e)) {
      out.push_back(e);
    }
    saflip::rt::TelemetryFrame f;
    while (telemetry->try_pop(f)) {
      frames.push_back(f.reached);
      planned_on_stale += f.planned && f.health.stale != saflip::core::StaleSensor::kNone ? 1 : 0;
      reached_in_hold += f.reached && f.state == MissionState::kHold ? 1 : 0;
      if (f.reached && f.state == MissionState::kInspect) {
        inspect_x_m.push_back(f.reached_pose.p_map_m.x());
      }
    }
    return out;
  }

  IdealVehicle vehicle;
  WallLidar lidar;
  SteadyImu imu;
  saflip::core::PlannerParams params{};
  saflip::core::MissionRoute route{};
  std::unique_ptr<saflip::rt::TelemetryRing> telemetry = std::make_unique<saflip::rt::TelemetryRing>();
  std::unique_ptr<saflip::rt::EventRing> events = std::make_unique<saflip::rt::EventRing>();
  saflip::rt::CycleIo io{};
  saflip::rt::FlightCycle cycle;
  std::int64_t t_ns = 1'000'000'000;
  std::vector<bool> frames;
  std::vector<double> inspect_x_m;  // reached inspection poses
  int planned_on_stale = 0;         // frames that planned on a scan while a sensor was stale
  int reached_in_hold = 0;          // frames that reported a reached reference while holding
};

TEST(FlightCycle, GivenMissingInterface_WhenInit_ThenRefused) {
  Rig rig;
  rig.io.imu = nullptr;
  EXPECT_FALSE(rig.init());
}

TEST(FlightCycle, GivenPlaneWallAndIdealVehicle_WhenStepped_ThenMissionFlownToDone) {
  Rig rig;
  ASSERT_TRUE(rig.init());
  std::vector<saflip::core::MissionEvent> events;
  for (int i = 0; i < 3000 && rig.cycle.state() != MissionState::kDone; ++i) {
    rig.step();
    for (const auto& e : rig.drain_events()) {
      events.push_back(e);
    }
  }
  ASSERT_EQ(rig.cycle.state(), MissionState::kDone);
  // 60 m of sweep at d_hov = 2 tan(34.7 deg) 20 m 0.2 = 5.5 m and 20 m of vertical switch at
  // d_vov = 3.3 m take well over 15 planned steps.
  EXPECT_GT(rig.vehicle.sent, 15U);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().reason, saflip::core::EventReason::kStarted);
  bool vertical = false;
  std::uint32_t landmarks = 0;
  for (const auto& e : events) {
    vertical = vertical || e.reason == saflip::core::EventReason::kVerticalSwitch;
    landmarks += (e.reason == saflip::core::EventReason::kLandmarkReached ||
                  e.reason == saflip::core::EventReason::kFirstLandmarkReached)
                     ? 1U
                     : 0U;
  }
  EXPECT_TRUE(vertical);
  EXPECT_EQ(landmarks, 3U);
  // Home: within the return tolerance of the start.
  EXPECT_LT((rig.vehicle.pose().p_map_m - Eigen::Vector3d(0.0, 0.0, 10.0)).norm(), 0.5 + 1e-9);
  std::size_t reached = 0;
  for (const bool r : rig.frames) {
    reached += r ? 1U : 0U;
  }
  EXPECT_GT(reached, 15U);
  // Every inspection pose holds d_view = 20 m to the wall.
  ASSERT_GT(rig.inspect_x_m.size(), 10U);
  for (const double x : rig.inspect_x_m) {
    EXPECT_NEAR(kWallX - x, rig.params.view.d_view_m, 0.1);
  }
}

TEST(FlightCycle, GivenInspecting_WhenImuFallsSilent_ThenHoldWithStaleSensorWithinLimit) {
  Rig rig;
  ASSERT_TRUE(rig.init());
  while (rig.cycle.state() != MissionState::kInspect && rig.t_ns < 60'000'000'000) {
    rig.step();
  }
  ASSERT_EQ(rig.cycle.state(), MissionState::kInspect);
  EXPECT_FALSE(rig.vehicle.last.hold);
  rig.drain_events();
  rig.imu.silent = true;
  const std::int64_t silent_since = rig.t_ns;
  while (rig.cycle.state() != MissionState::kHold && rig.t_ns - silent_since < 2'000'000'000) {
    rig.step();
  }
  ASSERT_EQ(rig.cycle.state(), MissionState::kHold);
  EXPECT_LE(rig.t_ns - silent_since, rig.params.safety.imu_max_age_ns + 20'000'000);
  const auto events = rig.drain_events();
  // Holding on a stale IMU: the autopilot is told to hold (not just sent the pose), the planner
  // does not run on the scans that keep arriving, and the hold pose is no capture.
  rig.planned_on_stale = 0;
  rig.reached_in_hold = 0;  // the cycle that entered the hold may have reached its reference
  for (int i = 0; i < 10; ++i) {
    rig.step();
  }
  EXPECT_EQ(rig.cycle.state(), MissionState::kHold);
  EXPECT_TRUE(rig.vehicle.last.hold);
  rig.drain_events();
  EXPECT_EQ(rig.planned_on_stale, 0);
  EXPECT_EQ(rig.reached_in_hold, 0);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().reason, saflip::core::EventReason::kStaleSensor);
  EXPECT_EQ(events.back().stale, saflip::core::StaleSensor::kImu);
  // The IMU comes back: the mission resumes.
  rig.imu.silent = false;
  for (int i = 0; i < 10 && rig.cycle.state() == MissionState::kHold; ++i) {
    rig.step();
  }
  EXPECT_EQ(rig.cycle.state(), MissionState::kInspect);
}

TEST(FlightCycle, GivenInspecting_WhenLidarFallsSilent_ThenHoldThenReturnAfterTimeout) {
  Rig rig;
  rig.params.safety.hold_timeout_ns = 1'000'000'000;
  ASSERT_TRUE(rig.init());
  while (rig.cycle.state() != MissionState::kInspect && rig.t_ns < 60'000'000'000) {
    rig.step();
  }
  rig.lidar.silent = true;
  bool held = false;
  for (int i = 0; i < 200 && rig.cycle.state() != MissionState::kReturn; ++i) {
    rig.step();
    held = held || rig.cycle.state() == MissionState::kHold;
  }
  EXPECT_TRUE(held);
  EXPECT_EQ(rig.cycle.state(), MissionState::kReturn);
}

TEST(FlightCycle, GivenInspecting_WhenPausedAndFlownElsewhere_ThenHoldsAtCurrentPoseAndResumesSameLandmark) {
  Rig rig;
  ASSERT_TRUE(rig.init());
  while (rig.cycle.state() != MissionState::kInspect && rig.t_ns < 60'000'000'000) {
    rig.step();
  }
  ASSERT_EQ(rig.cycle.state(), MissionState::kInspect);
  const std::uint32_t landmark = rig.cycle.planner().mission().landmark();
  rig.cycle.pause(rig.t_ns);
  rig.vehicle.follow = false;
  // The pilot flies 8 m back from the wall: the hold follows the vehicle, flagged as a hold.
  const ViewPose elsewhere{rig.vehicle.pose().p_map_m + Eigen::Vector3d(-8.0, 0.0, 0.0), 0.0};
  rig.vehicle.move_to(elsewhere);
  for (int i = 0; i < 200; ++i) {  // 4 s: longer than no timeout would allow without the pause
    rig.step();
    ASSERT_TRUE(rig.vehicle.last.hold);
    ASSERT_TRUE(rig.vehicle.last.pose.p_map_m.isApprox(elsewhere.p_map_m));
    ASSERT_FALSE(rig.cycle.last_frame().reached);  // a hold is never a capture
  }
  EXPECT_EQ(rig.cycle.state(), MissionState::kInspect);
  EXPECT_EQ(rig.cycle.planner().mission().landmark(), landmark);
  EXPECT_TRUE(rig.cycle.last_frame().paused);
  // Control comes back: a fresh plan from where the vehicle is, same landmark, flown to the end.
  rig.vehicle.follow = true;
  rig.cycle.resume(rig.t_ns);
  rig.step();
  EXPECT_FALSE(rig.cycle.last_frame().paused);
  EXPECT_TRUE(rig.cycle.last_frame().planned);
  EXPECT_FALSE(rig.vehicle.last.hold);
  EXPECT_EQ(rig.cycle.planner().mission().landmark(), landmark);
  for (int i = 0; i < 3000 && rig.cycle.state() != MissionState::kDone; ++i) {
    rig.step();
  }
  EXPECT_EQ(rig.cycle.state(), MissionState::kDone);
}

TEST(FlightCycle, GivenIdle_WhenPaused_ThenMissionDoesNotStartUntilResumed) {
  Rig rig;
  ASSERT_TRUE(rig.init());
  rig.cycle.pause(rig.t_ns);
  for (int i = 0; i < 50; ++i) {
    rig.step();
  }
  EXPECT_EQ(rig.cycle.state(), MissionState::kIdle);
  rig.cycle.resume(rig.t_ns);
  rig.step();
  EXPECT_NE(rig.cycle.state(), MissionState::kIdle);
}

TEST(FlightCycle, GivenHolding_WhenPausedLongerThanHoldTimeout_ThenPausedTimeDoesNotCount) {
  Rig rig;
  rig.params.safety.hold_timeout_ns = 2'000'000'000;
  ASSERT_TRUE(rig.init());
  while (rig.cycle.state() != MissionState::kInspect && rig.t_ns < 60'000'000'000) {
    rig.step();
  }
  rig.imu.silent = true;
  while (rig.cycle.state() != MissionState::kHold) {
    rig.step();
  }
  rig.cycle.pause(rig.t_ns);
  for (int i = 0; i < 250; ++i) {  // 5 s paused
    rig.step();
  }
  rig.imu.silent = false;
  rig.cycle.resume(rig.t_ns);
  for (int i = 0; i < 10 && rig.cycle.state() == MissionState::kHold; ++i) {
    rig.step();
  }
  EXPECT_EQ(rig.cycle.state(), MissionState::kInspect);
}

TEST(FlightCycle, GivenInspecting_WhenPoseResets_ThenOldReferenceNotSentAndReplanned) {
  Rig rig;
  ASSERT_TRUE(rig.init());
  while (rig.cycle.state() != MissionState::kInspect && rig.t_ns < 60'000'000'000) {
    rig.step();
  }
  const ViewPose before_reference = rig.cycle.last_frame().reference;
  // The estimator jumps 3 m: the cycle holds at the new estimate instead of the old plan.
  rig.vehicle.epoch = 1;
  rig.vehicle.follow = false;
  const ViewPose jumped{rig.vehicle.pose().p_map_m + Eigen::Vector3d(0.0, 3.0, 0.0), 0.0};
  rig.vehicle.move_to(jumped);
  rig.lidar.silent = true;  // no new scan yet
  rig.step();
  EXPECT_TRUE(rig.cycle.last_frame().pose_reset);
  EXPECT_EQ(rig.cycle.health().pose_resets, 1U);
  EXPECT_TRUE(rig.vehicle.last.hold);
  EXPECT_TRUE(rig.vehicle.last.pose.p_map_m.isApprox(jumped.p_map_m));
  EXPECT_FALSE(rig.vehicle.last.pose.p_map_m.isApprox(before_reference.p_map_m));
  // The next scan is planned on at once.
  rig.lidar.silent = false;
  rig.vehicle.follow = true;
  rig.step();
  EXPECT_TRUE(rig.cycle.last_frame().planned);
  EXPECT_FALSE(rig.vehicle.last.hold);
}

TEST(FlightCycle, GivenInspecting_WhenReturnCommanded_ThenReturnsHome) {
  Rig rig;
  ASSERT_TRUE(rig.init());
  while (rig.cycle.state() != MissionState::kInspect && rig.t_ns < 60'000'000'000) {
    rig.step();
  }
  ASSERT_TRUE(rig.cycle.command_return(rig.t_ns));
  EXPECT_EQ(rig.cycle.state(), MissionState::kReturn);
  EXPECT_FALSE(rig.cycle.command_return(rig.t_ns));  // already returning
  const auto events = rig.drain_events();
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().reason, saflip::core::EventReason::kCommandedReturn);
  for (int i = 0; i < 3000 && rig.cycle.state() != MissionState::kDone; ++i) {
    rig.step();
  }
  EXPECT_EQ(rig.cycle.state(), MissionState::kDone);
}

TEST(FlightCycle, GivenNoImuRequired_WhenImuSilent_ThenNoHold) {
  Rig rig;
  saflip::rt::CycleConfig cfg;
  cfg.imu_required = false;
  rig.imu.silent = true;
  ASSERT_TRUE(rig.cycle.init(cfg, rig.params, rig.route, rig.io));
  for (int i = 0; i < 300; ++i) {
    rig.step();
    ASSERT_NE(rig.cycle.state(), MissionState::kHold);
  }
  EXPECT_NE(rig.cycle.state(), MissionState::kIdle);
}

// Health sums every LiDAR drop reason and counts every reference the autopilot link refused.
TEST(FlightCycle, GivenLidarDropsAndARefusingLink_WhenStepped_ThenHealthSumsDropsAndCountsFailures) {
  Rig rig;
  ASSERT_TRUE(rig.init());
  rig.lidar.counters().count(saflip::hal::LidarDrop::kWrongSize, 3);
  rig.lidar.counters().count(saflip::hal::LidarDrop::kBadMarker, 4);
  for (int i = 0; i < 5; ++i) {
    rig.step();
  }
  ASSERT_TRUE(rig.cycle.last_frame().has_reference);
  EXPECT_EQ(rig.cycle.last_frame().health.lidar_dropped_packets, 7U);
  EXPECT_EQ(rig.cycle.last_frame().health.reference_send_failures, 0U);
  rig.vehicle.refuse = true;
  for (int i = 0; i < 4; ++i) {
    rig.step();
  }
  EXPECT_EQ(rig.cycle.last_frame().health.reference_send_failures, 4U);
}

// Deskew (filter.deskew, on by default): the planned scan is the arrived one moved to the time
// of the pose that places it, each point by its own offset; off, it is the scan as it came.
TEST(FlightCycle, GivenYawRateAndTimedScans_WhenPlanned_ThenThePlannedScanIsDeskewedToItsPoseTime) {
  constexpr double kRate = 0.5;  // rad/s about body z
  for (const bool on : {true, false}) {
    Rig rig;
    rig.params.filter.deskew = on;
    rig.lidar.timed = true;
    rig.imu.omega = {0.0, 0.0, kRate};
    ASSERT_TRUE(rig.init());
    // The vehicle stays put (ideal autopilot, hovering at its start); the IMU reports a turn, so
    // the deskewed points are the raw ones turned by kRate x (t_i - t_ref).
    rig.vehicle.follow = false;
    rig.lidar.silent = true;  // the IMU first: a scan needs rates over its whole window
    for (int i = 0; i < 8; ++i) {
      rig.step();
    }
    rig.lidar.silent = false;
    for (int i = 0; i < 20 && !rig.cycle.last_frame().planned; ++i) {
      rig.step();
    }
    ASSERT_TRUE(rig.cycle.last_frame().planned);
    const saflip::hal::LidarScan& planned = rig.cycle.planned_scan();
    WallLidar raw_source(rig.vehicle);
    raw_source.timed = true;
    saflip::hal::LidarScan raw;
    ASSERT_TRUE(raw.init(raw_source.rings(), raw_source.max_columns()));
    ASSERT_EQ(raw_source.poll(raw), saflip::hal::LidarPoll::kScan);
    const std::int64_t t_ref = rig.t_ns;  // the pose the scan was placed with: taken at its arrival
    std::size_t moved = 0;
    for (std::size_t i = 0; i < planned.size(); ++i) {
      if (planned.valid()[i] == 0) {
        continue;
      }
      const double dt_s = static_cast<double>(planned.meta.t_ns + planned.t_offset_ns()[i] - t_ref) * 1e-9;
      const Eigen::Vector3d p = raw.xyz_m()[i].cast<double>();
      const Eigen::Vector3d expected =
          on ? Eigen::Vector3d(Eigen::AngleAxisd(kRate * dt_s, Eigen::Vector3d::UnitZ()) * p) : p;
      ASSERT_NEAR((planned.xyz_m()[i].cast<double>() - expected).norm(), 0.0, 1e-4) << i;
      moved += (expected - p).norm() > 0.1 ? 1U : 0U;
    }
    const saflip::rt::Health& h = rig.cycle.health();
    EXPECT_EQ(h.deskew_on, on);
    EXPECT_EQ(h.deskew.scans_deskewed, on ? 1U : 0U);
    EXPECT_EQ(h.scans_not_deskewed, 0U);
    if (on) {
      EXPECT_GT(moved, 1000U);  // the test can fail: most points move by decimetres
    }
  }
}

TEST(FlightCycle, GivenScansWithoutTimeOffsets_WhenPlanned_ThenPlannedAsTheyCameAndCounted) {
  Rig rig;  // the fake LiDAR without `timed`: every offset 0
  rig.imu.omega = {0.0, 0.0, 0.5};
  ASSERT_TRUE(rig.init());
  for (int i = 0; i < 12; ++i) {
    rig.step();
  }
  const saflip::rt::Health& h = rig.cycle.health();
  EXPECT_GT(h.deskew.scans_without_time_offsets, 0U);
  EXPECT_EQ(h.scans_not_deskewed, h.deskew.scans_without_time_offsets);
  EXPECT_EQ(h.deskew.scans_deskewed, 0U);
}

TEST(FlightCycle, GivenImuNone_WhenInit_ThenNothingIsDeskewed) {
  Rig rig;
  rig.lidar.timed = true;
  saflip::rt::CycleConfig cfg;
  cfg.imu_required = false;
  ASSERT_TRUE(rig.cycle.init(cfg, rig.params, rig.route, rig.io));
  for (int i = 0; i < 10; ++i) {
    rig.step();
  }
  EXPECT_FALSE(rig.cycle.health().deskew_on);
  EXPECT_EQ(rig.cycle.health().deskew.scans_deskewed, 0U);
}

TEST(FlightCycle, GivenStartedMission_WhenStepped_ThenNoAllocationNoPageFault) {
  Rig rig;
  ASSERT_TRUE(rig.init());
  for (int i = 0; i < 40; ++i) {  // start-up, first plans, first touch of every buffer
    rig.step();
    rig.drain_events();
  }
  ASSERT_NE(rig.cycle.state(), MissionState::kIdle);
  saflip::test::AllocGuard guard;
  for (int i = 0; i < 30; ++i) {
    rig.step();
  }
  const auto stats = guard.stop();
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(stats));
  EXPECT_TRUE(rig.cycle.last_frame().have_pose);
}

// Deskew on and every scan timed and turning, guarded while the mission is still planning, so
// plans inside the guard deskew whole scans.
TEST(FlightCycle, GivenDeskewAndPlansInFlight_WhenStepped_ThenNoAllocationNoPageFault) {
  Rig rig;
  rig.lidar.timed = true;
  rig.imu.omega = {0.01, -0.02, 0.3};
  ASSERT_TRUE(rig.init());
  for (int i = 0; i < 14; ++i) {  // the IMU covers a sweep from the 6th cycle; first deskews, first touches
    rig.step();
    rig.drain_events();
  }
  ASSERT_GT(rig.cycle.health().deskew.scans_deskewed, 2U);
  const saflip::rt::Health before = rig.cycle.health();
  saflip::test::AllocGuard guard;
  for (int i = 0; i < 10; ++i) {
    rig.step();
  }
  const auto stats = guard.stop();
  EXPECT_TRUE(saflip::test::no_alloc_no_fault(stats));
  EXPECT_NE(rig.cycle.state(), MissionState::kDone);
  EXPECT_GT(rig.cycle.health().deskew.scans_deskewed, before.deskew.scans_deskewed + 5);
  EXPECT_EQ(rig.cycle.health().scans_not_deskewed, before.scans_not_deskewed);
}

}  // namespace
