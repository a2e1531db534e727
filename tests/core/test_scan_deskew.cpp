// Scan deskew (core/scan_deskew.hpp): each point moved by its own firing time to the reference
// time, with the IMU's rate and the pose's velocity; refusals pass the scan through and count.
#include "saflip/core/scan_deskew.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "saflip/test/alloc_guard.hpp"

namespace {

using saflip::core::DeskewMotion;
using saflip::core::DeskewParams;
using saflip::core::DeskewPoints;
using saflip::core::DeskewResult;
using saflip::core::ScanDeskew;
using saflip::core::Transform;

constexpr std::int64_t kT0 = 5'000'000'000;                // the scan's first firing
constexpr std::int64_t kRateStep = 5'000'000;              // a 200 Hz IMU
constexpr double kTurn = 30.0 * std::numbers::pi / 180.0;  // 30 deg/s

// A 4-ring x 20-column scan spread over 0.1 s, points 10-25 m away all round, one invalid.
struct Scan {
  Scan() {
    for (std::uint32_t c = 0; c < 20; ++c) {
      for (std::uint32_t r = 0; r < 4; ++r) {
        const double az = 2.0 * std::numbers::pi * c / 20.0;
        const double range = 10.0 + 5.0 * r;
        xyz.emplace_back(static_cast<float>(range * std::cos(az)), static_cast<float>(range * std::sin(az)),
                         static_cast<float>(-2.0 + r));
        t_offset.push_back(c * 5'000'000U + r * 2'304U);
        valid.push_back(1);
      }
    }
    valid[7] = 0;
    xyz[7] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
    original = xyz;
  }
  [[nodiscard]] DeskewPoints points() { return {xyz, t_offset, valid, kT0}; }
  [[nodiscard]] std::int64_t t(std::size_t i) const { return kT0 + t_offset[i]; }
  std::vector<Eigen::Vector3f> xyz;
  std::vector<Eigen::Vector3f> original;
  std::vector<std::uint32_t> t_offset;
  std::vector<std::uint8_t> valid;
};

void feed(ScanDeskew& d, std::int64_t from_ns, std::int64_t to_ns, const Eigen::Vector3d& omega) {
  for (std::int64_t t = from_ns; t <= to_ns; t += kRateStep) {
    ASSERT_TRUE(d.add_rate(t, omega));
  }
}

Eigen::Matrix3d yaw(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

ScanDeskew make(const Transform& T_base_sensor = Transform::Identity(), const DeskewParams& p = {}) {
  ScanDeskew d;
  EXPECT_TRUE(d.init(p, T_base_sensor));
  return d;
}

void expect_unchanged(const Scan& s) {
  for (std::size_t i = 0; i < s.xyz.size(); ++i) {
    if (s.valid[i] != 0) {
      EXPECT_EQ(s.xyz[i], s.original[i]) << i;
    }
  }
}

TEST(ScanDeskew, GivenPureYawRate_WhenDeskewed_ThenEachPointRotatedByItsOwnTimeToTheReference) {
  ScanDeskew d = make();
  feed(d, kT0 - 20'000'000, kT0 + 200'000'000, {0.0, 0.0, kTurn});
  Scan s;
  const std::int64_t t_ref = kT0 + 112'000'000;  // after the last firing, as the cycle's pose is
  ASSERT_EQ(d.deskew(s.points(), {t_ref, Eigen::Quaterniond(yaw(0.7)), Eigen::Vector3d::Zero()}),
            DeskewResult::kDeskewed);
  for (std::size_t i = 0; i < s.xyz.size(); ++i) {
    if (s.valid[i] == 0) {
      EXPECT_TRUE(std::isnan(s.xyz[i].x()));
      continue;
    }
    // R_b(t_ref)^T R_b(t_i) = yaw(w (t_i - t_ref)): the earliest point turns back by 3.4 deg.
    const Eigen::Vector3d expected =
        yaw(kTurn * static_cast<double>(s.t(i) - t_ref) * 1e-9) * s.original[i].cast<double>();
    EXPECT_NEAR((s.xyz[i].cast<double>() - expected).norm(), 0.0, 2e-5) << i;
  }
  EXPECT_EQ(d.counters().scans_deskewed, 1U);
}

TEST(ScanDeskew, GivenPitchedOffsetSensor_WhenYawing_ThenTheRotationActsAboutTheBodyNotTheSensor) {
  Transform T_bs = Transform::Identity();
  T_bs.linear() = Eigen::AngleAxisd(10.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T_bs.translation() = Eigen::Vector3d(0.15, 0.0, -0.08);
  ScanDeskew d = make(T_bs);
  feed(d, kT0 - 20'000'000, kT0 + 200'000'000, {0.0, 0.0, -kTurn});
  Scan s;
  const std::int64_t t_ref = kT0 + 50'000'000;  // mid-scan: points before and after it
  ASSERT_EQ(d.deskew(s.points(), {t_ref, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()}),
            DeskewResult::kDeskewed);
  for (std::size_t i = 0; i < s.xyz.size(); ++i) {
    if (s.valid[i] == 0) {
      continue;
    }
    Transform body = Transform::Identity();
    body.linear() = yaw(-kTurn * static_cast<double>(s.t(i) - t_ref) * 1e-9);
    const Eigen::Vector3d expected = T_bs.inverse() * body * T_bs * s.original[i].cast<double>();
    EXPECT_NEAR((s.xyz[i].cast<double>() - expected).norm(), 0.0, 2e-5) << i;
  }
}

TEST(ScanDeskew, GivenPureTranslation_WhenDeskewed_ThenEachPointShiftedByVelocityTimesItsTimeInTheBodyFrame) {
  ScanDeskew d = make();
  feed(d, kT0 - 20'000'000, kT0 + 200'000'000, Eigen::Vector3d::Zero());
  Scan s;
  const std::int64_t t_ref = kT0 + 100'000'000;
  // Heading north (yaw 90 deg) and flying east at 4 m/s: in the body frame the vehicle moves
  // along -y (its right), so p_ref = p + v_base (t_i - t_ref) = p + (0, -4, 0) (t_i - t_ref): a point
  // fired 0.1 s before t_ref lies 0.4 m further to the left of where the sensor is at t_ref.
  ASSERT_EQ(d.deskew(s.points(), {t_ref, Eigen::Quaterniond(yaw(std::numbers::pi / 2.0)), {4.0, 0.0, 0.0}}),
            DeskewResult::kDeskewed);
  for (std::size_t i = 0; i < s.xyz.size(); ++i) {
    if (s.valid[i] == 0) {
      continue;
    }
    const double dt_s = static_cast<double>(s.t(i) - t_ref) * 1e-9;
    const Eigen::Vector3d expected = s.original[i].cast<double>() + Eigen::Vector3d(0.0, -4.0 * dt_s, 0.0);
    EXPECT_NEAR((s.xyz[i].cast<double>() - expected).norm(), 0.0, 1e-5) << i;
  }
  // The first point (t_i - t_ref = -0.1 s) moved by exactly 0.4 m along +y.
  EXPECT_NEAR(s.xyz[0].y() - s.original[0].y(), 0.4F, 1e-5F);
}

TEST(ScanDeskew, GivenNoMotion_WhenDeskewed_ThenEveryPointIsBitForBitUnchanged) {
  ScanDeskew d = make();
  feed(d, kT0 - 20'000'000, kT0 + 200'000'000, Eigen::Vector3d::Zero());
  Scan s;
  ASSERT_EQ(d.deskew(s.points(), {kT0 + 100'000'000, Eigen::Quaterniond(yaw(1.0)), Eigen::Vector3d::Zero()}),
            DeskewResult::kDeskewed);
  expect_unchanged(s);
}

TEST(ScanDeskew, GivenRateStepMidScan_WhenDeskewed_ThenRotationStartsWhereTheRateDoes) {
  ScanDeskew d = make();
  // Samples stamped up to 50 ms report 0; later ones w: each covers the interval ending at its
  // stamp, so the body turns only after 50 ms: yaw(t) = w max(0, t - 50 ms).
  feed(d, kT0 - 20'000'000, kT0 + 50'000'000, Eigen::Vector3d::Zero());
  feed(d, kT0 + 55'000'000, kT0 + 200'000'000, {0.0, 0.0, kTurn});
  Scan s;
  const std::int64_t t_ref = kT0 + 100'000'000;
  ASSERT_EQ(d.deskew(s.points(), {t_ref, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()}),
            DeskewResult::kDeskewed);
  const auto yaw_at = [](std::int64_t t) {
    return kTurn * std::max(0.0, static_cast<double>(t - kT0 - 50'000'000) * 1e-9);
  };
  for (std::size_t i = 0; i < s.xyz.size(); ++i) {
    if (s.valid[i] == 0) {
      continue;
    }
    const Eigen::Vector3d expected = yaw(yaw_at(s.t(i)) - yaw_at(t_ref)) * s.original[i].cast<double>();
    EXPECT_NEAR((s.xyz[i].cast<double>() - expected).norm(), 0.0, 2e-5) << i;
  }
}

TEST(ScanDeskew, GivenGyroBias_WhenRatesCarryIt_ThenItIsRemovedBeforeIntegrating) {
  DeskewParams p;
  p.gyro_bias_rad_s = {0.01, -0.02, 0.03};
  ScanDeskew d = make(Transform::Identity(), p);
  feed(d, kT0 - 20'000'000, kT0 + 200'000'000, p.gyro_bias_rad_s);  // at rest: only the bias
  Scan s;
  ASSERT_EQ(d.deskew(s.points(), {kT0 + 100'000'000, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()}),
            DeskewResult::kDeskewed);
  expect_unchanged(s);
}

TEST(ScanDeskew, GivenScanWithoutTimeOffsets_WhenDeskewed_ThenPassedThroughAndCounted) {
  ScanDeskew d = make();
  feed(d, kT0 - 20'000'000, kT0 + 200'000'000, {0.0, 0.0, kTurn});
  Scan s;
  std::fill(s.t_offset.begin(), s.t_offset.end(), 0U);
  EXPECT_EQ(d.deskew(s.points(), {kT0 + 100'000'000, Eigen::Quaterniond::Identity(), {4.0, 0.0, 0.0}}),
            DeskewResult::kNoTimeOffsets);
  expect_unchanged(s);
  EXPECT_EQ(d.counters().scans_without_time_offsets, 1U);
  EXPECT_EQ(d.counters().scans_deskewed, 0U);
}

TEST(ScanDeskew, GivenNonFiniteRates_WhenAdded_ThenRefusedCountedAndNeverIntegrated) {
  ScanDeskew d = make();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (std::int64_t t = kT0 - 20'000'000; t <= kT0 + 200'000'000; t += kRateStep) {
    EXPECT_FALSE(d.add_rate(t, {0.0, 0.0, nan}));
    EXPECT_FALSE(d.add_rate(t, {inf, 0.0, 0.0}));
  }
  EXPECT_EQ(d.counters().rates_non_finite, 90U);
  EXPECT_EQ(d.rate_count(), 0U);
  Scan s;
  // Only refused rates: the window has no rate at all, so the scan is passed through (no NaN).
  EXPECT_EQ(d.deskew(s.points(), {kT0 + 100'000'000, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()}),
            DeskewResult::kNoRates);
  expect_unchanged(s);
  EXPECT_EQ(d.counters().scans_without_rates, 1U);
}

TEST(ScanDeskew, GivenImuSilentForPartOfTheScan_WhenDeskewed_ThenPassedThroughAndCounted) {
  ScanDeskew d = make();
  feed(d, kT0 - 20'000'000, kT0 + 20'000'000, {0.0, 0.0, kTurn});
  feed(d, kT0 + 90'000'000, kT0 + 200'000'000, {0.0, 0.0, kTurn});  // 70 ms gap > 50 ms
  Scan s;
  EXPECT_EQ(d.deskew(s.points(), {kT0 + 100'000'000, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()}),
            DeskewResult::kNoRates);
  expect_unchanged(s);
  // The newest rate is held for at most max_rate_gap_ns past the last sample.
  ScanDeskew late = make();
  feed(late, kT0 - 20'000'000, kT0 + 40'000'000, {0.0, 0.0, kTurn});
  EXPECT_EQ(late.deskew(s.points(), {kT0 + 100'000'000, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()}),
            DeskewResult::kNoRates);
  ScanDeskew held = make();
  feed(held, kT0 - 20'000'000, kT0 + 60'000'000, {0.0, 0.0, kTurn});
  EXPECT_EQ(held.deskew(s.points(), {kT0 + 100'000'000, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()}),
            DeskewResult::kDeskewed);
}

TEST(ScanDeskew, GivenBadMotion_WhenDeskewed_ThenPassedThroughAndCounted) {
  ScanDeskew d = make();
  feed(d, kT0 - 20'000'000, kT0 + 900'000'000, {0.0, 0.0, kTurn});
  Scan s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(d.deskew(s.points(), {kT0 + 100'000'000, Eigen::Quaterniond::Identity(), {nan, 0.0, 0.0}}),
            DeskewResult::kBadMotion);
  // A pose 0.6 s after the first firing: beyond max_window_ns (0.5 s).
  EXPECT_EQ(d.deskew(s.points(), {kT0 + 600'000'000, Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero()}),
            DeskewResult::kBadMotion);
  expect_unchanged(s);
  EXPECT_EQ(d.counters().scans_bad_motion, 2U);
}

TEST(ScanDeskew, GivenOutOfOrderRate_WhenAdded_ThenRefusedAndCounted) {
  ScanDeskew d = make();
  EXPECT_TRUE(d.add_rate(kT0, Eigen::Vector3d::Zero()));
  EXPECT_FALSE(d.add_rate(kT0 - 1, Eigen::Vector3d::Zero()));
  EXPECT_TRUE(d.add_rate(kT0, {0.0, 0.0, 1.0}));  // same stamp: replaces
  EXPECT_EQ(d.rate_count(), 1U);
  EXPECT_EQ(d.counters().rates_out_of_order, 1U);
}

TEST(ScanDeskew, GivenBadParameters_WhenInit_ThenRefused) {
  ScanDeskew d;
  DeskewParams p;
  p.rate_capacity = 0;
  EXPECT_FALSE(d.init(p, Transform::Identity()));
  p = {};
  p.knot_step_ns = 0;
  EXPECT_FALSE(d.init(p, Transform::Identity()));
  p = {};
  p.max_window_ns = p.knot_step_ns - 1;
  EXPECT_FALSE(d.init(p, Transform::Identity()));
  p = {};
  p.gyro_bias_rad_s.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(d.init(p, Transform::Identity()));
}

TEST(ScanDeskew, GivenFullHistory_WhenRatesKeepComing_ThenOldestDroppedAndDeskewDoesNotAllocate) {
  DeskewParams p;
  p.rate_capacity = 64;  // 0.32 s at 200 Hz: the window still fits
  ScanDeskew d = make(Transform::Identity(), p);
  feed(d, kT0 - 1'000'000'000, kT0 - 25'000'000, {0.0, 0.0, -kTurn});  // pushed out below
  Scan s;
  Scan warm;
  feed(d, kT0 - 20'000'000, kT0 + 200'000'000, {0.0, 0.0, kTurn});
  EXPECT_EQ(d.rate_count(), 64U);
  const DeskewMotion m{kT0 + 112'000'000, Eigen::Quaterniond::Identity(), {1.0, 2.0, 0.0}};
  ASSERT_EQ(d.deskew(warm.points(), m), DeskewResult::kDeskewed);
  saflip::test::AllocGuard guard;
  const DeskewResult r = d.deskew(s.points(), m);
  (void)d.add_rate(kT0 + 205'000'000, {0.0, 0.0, kTurn});
  EXPECT_TRUE(saflip::test::no_alloc(guard.stop()));
  EXPECT_EQ(r, DeskewResult::kDeskewed);
  for (std::size_t i = 0; i < s.xyz.size(); ++i) {
    if (s.valid[i] != 0) {
      EXPECT_EQ(s.xyz[i], warm.xyz[i]) << i;
      EXPECT_NE(s.xyz[i], s.original[i]) << i;
    }
  }
}

}  // namespace
