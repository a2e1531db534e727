// The simulated multirotor: it reaches references within its limits, rejects steady wind,
// stays near its hover point in gusts, and its estimate carries the configured noise - all
// seeded and reproducible.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "saflip/sim/vehicle/multirotor.hpp"

namespace saflip::sim {
namespace {

constexpr std::int64_t kStep = 10'000'000;  // 10 ms
constexpr double kDt = 0.01;
constexpr double kDeg = std::numbers::pi / 180.0;

VehicleParams calm() {
  VehicleParams p;
  p.noise = EstimateNoise{0.0, 0.0, 30.0, 0.0, 2};
  return p;
}

TEST(Multirotor, GivenAReferenceTwentyMetresAwayInCalmAirThenItArrivesWithinItsLimitsAndWithoutOvershoot) {
  const VehicleParams p = calm();
  Multirotor m(p, {{0, 0, 10}, 0.0}, 0);
  m.set_reference({{20, 0, 14}, 0.0});
  double max_speed = 0.0, max_vspeed = 0.0, max_accel = 0.0, max_x = 0.0;
  for (int i = 0; i < 3000; ++i) {  // 30 s
    m.step(kStep);
    const auto& s = m.state();
    max_speed = std::max(max_speed, std::hypot(s.v_map_mps.x(), s.v_map_mps.y()));
    max_vspeed = std::max(max_vspeed, std::abs(s.v_map_mps.z()));
    max_accel = std::max(max_accel, s.a_map_mps2.norm());
    max_x = std::max(max_x, s.p_map_m.x());
  }
  EXPECT_LT((m.state().p_map_m - Eigen::Vector3d(20, 0, 14)).norm(), 0.02);
  EXPECT_LE(max_accel, p.limits.accel_max_mps2 + 1e-9);
  EXPECT_LE(max_speed, p.limits.speed_max_mps * 1.02);
  EXPECT_GT(max_speed, p.limits.speed_max_mps * 0.9);  // it does use the speed it has
  EXPECT_LE(max_vspeed, p.limits.vertical_speed_max_mps * 1.02);
  EXPECT_LT(max_x - 20.0, 0.05);
}

TEST(Multirotor, GivenAYawReferenceAcrossTheWrapThenItTurnsTheShortWayAtMostAtTheRateLimit) {
  const VehicleParams p = calm();
  Multirotor m(p, {{0, 0, 10}, 170 * kDeg}, 0);
  m.set_reference({{0, 0, 10}, -150 * kDeg});  // 40 deg away through 180
  double prev = m.state().yaw_rad;
  double max_rate = 0.0;
  for (int i = 0; i < 400; ++i) {
    m.step(kStep);
    const double d = core::wrap_pi(m.state().yaw_rad - prev);
    EXPECT_GE(d, -1e-12) << "turned the long way at step " << i;
    max_rate = std::max(max_rate, std::abs(d) / kDt);
    prev = m.state().yaw_rad;
  }
  EXPECT_LE(max_rate, p.limits.yaw_rate_max_rps + 1e-9);
  EXPECT_GT(max_rate, 0.99 * p.limits.yaw_rate_max_rps);
  EXPECT_NEAR(core::wrap_pi(m.state().yaw_rad + 150 * kDeg), 0.0, 1e-3);
}

TEST(Multirotor, GivenSteadyWindThenTheIntegralHoldsTheHoverPoint) {
  VehicleParams p = calm();
  p.wind.mean_mps = {4.0, -2.0, 0.0};
  Multirotor m(p, {{0, 0, 10}, 0.0}, 0);
  double early_error = 0.0;
  for (int i = 0; i < 6000; ++i) {
    m.step(kStep);
    if (i < 300) {
      early_error = std::max(early_error, (m.state().p_map_m - Eigen::Vector3d(0, 0, 10)).norm());
    }
  }
  EXPECT_GT(early_error, 0.1);  // the wind did push it
  EXPECT_LT((m.state().p_map_m - Eigen::Vector3d(0, 0, 10)).norm(), 0.01);
}

TEST(Multirotor, GivenGustsThenTheWindHasTheConfiguredSpreadAndTheVehicleStaysNearItsReference) {
  VehicleParams p = calm();
  p.wind.gust_std_mps = 1.5;
  p.wind.gust_time_constant_s = 2.0;
  Multirotor m(p, {{0, 0, 10}, 0.0}, 0);
  double sum2 = 0.0, max_err = 0.0;
  const int n = 60000;  // 600 s: 300 gust time constants
  for (int i = 0; i < n; ++i) {
    m.step(kStep);
    sum2 += m.state().wind_mps.x() * m.state().wind_mps.x();
    max_err = std::max(max_err, (m.state().p_map_m - Eigen::Vector3d(0, 0, 10)).norm());
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 1.5, 0.3);
  EXPECT_GT(max_err, 0.02);
  EXPECT_LT(max_err, 1.0);
}

TEST(Multirotor, GivenTheSameSeedsThenTwoFlightsAreIdenticalAndAnotherWindSeedDiffers) {
  VehicleParams p;
  p.wind.gust_std_mps = 1.0;
  auto fly = [](const VehicleParams& prm) {
    Multirotor m(prm, {{0, 0, 10}, 0.0}, 0);
    m.set_reference({{10, 5, 12}, 1.0});
    std::vector<double> xs;
    for (int i = 0; i < 500; ++i) {
      m.step(kStep);
      xs.push_back(m.state().p_map_m.x());
      xs.push_back(m.estimate().p_map_m.y());
    }
    return xs;
  };
  EXPECT_EQ(fly(p), fly(p));
  VehicleParams q = p;
  q.wind.seed = 99;
  EXPECT_NE(fly(p), fly(q));
}

TEST(Multirotor, GivenWhiteEstimateNoiseThenTheEstimateErrorHasTheConfiguredStandardDeviation) {
  VehicleParams p = calm();
  p.noise = EstimateNoise{0.1, 0.0, 30.0, 0.5 * kDeg, 5};
  Multirotor m(p, {{0, 0, 10}, 0.3}, 0);
  double s2 = 0.0, y2 = 0.0, mean = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    m.step(kStep);
    const Eigen::Vector3d e = m.estimate().p_map_m - m.state().p_map_m;
    s2 += e.x() * e.x();
    mean += e.x();
    const double ye = core::wrap_pi(m.estimate().yaw_rad - m.state().yaw_rad);
    y2 += ye * ye;
  }
  EXPECT_NEAR(std::sqrt(s2 / n), 0.1, 0.005);
  EXPECT_NEAR(mean / n, 0.0, 0.005);
  EXPECT_NEAR(std::sqrt(y2 / n), 0.5 * kDeg, 0.05 * kDeg);
  EXPECT_EQ(m.state().t_ns, n * kStep);
}

TEST(VehicleParams, GivenANonPositiveLimitThenValidationNamesIt) {
  VehicleParams p;
  EXPECT_EQ(p.validate(), "");
  p.limits.accel_max_mps2 = 0.0;
  EXPECT_NE(p.validate().find("accel_max_mps2"), std::string::npos);
  p = VehicleParams{};
  p.wind.gust_time_constant_s = -1.0;
  EXPECT_NE(p.validate().find("gust_time_constant_s"), std::string::npos);
}

}  // namespace
}  // namespace saflip::sim
