// Pins every frame and convention conversion on hand-computed cases (DESIGN 3).
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "saflip/core/frames.hpp"
#include "saflip/core/pose.hpp"

namespace {

using saflip::core::frd_to_flu;
using saflip::core::ned_to_enu;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

void expect_vec(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol = 1e-12) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(a.z(), b.z(), tol);
}

// Quaternions q and -q are the same rotation.
void expect_same_rotation(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double tol = 1e-12) {
  EXPECT_NEAR(std::abs(a.dot(b)), 1.0, tol) << "a=" << a.coeffs().transpose() << " b=" << b.coeffs().transpose();
}

TEST(Frames, GivenNedVector_WhenConvertedToEnu_ThenAxesSwapAndZFlips) {
  expect_vec(ned_to_enu({1, 2, 3}), {2, 1, -3});
  expect_vec(saflip::core::enu_to_ned({2, 1, -3}), {1, 2, 3});
  // North 10 m, east 0, 5 m below the origin -> ENU y 10, z -5.
  expect_vec(ned_to_enu({10, 0, 5}), {0, 10, -5});
}

TEST(Frames, GivenFrdVector_WhenConvertedToFlu_ThenYAndZFlip) {
  expect_vec(frd_to_flu({1, 2, 3}), {1, -2, -3});
  expect_vec(saflip::core::flu_to_frd({1, -2, -3}), {1, 2, 3});
  // A level IMU at rest measures specific force "up": -g along FRD z, +g along FLU z.
  expect_vec(frd_to_flu({0, 0, -9.81}), {0, 0, 9.81});
}

TEST(Frames, GivenLevelBodyFacingNorthInNed_WhenConverted_ThenEnuYawIsNinetyDegrees) {
  const Eigen::Quaterniond q_enu_flu = saflip::core::q_ned_frd_to_q_enu_flu(Eigen::Quaterniond::Identity());
  expect_same_rotation(q_enu_flu, Eigen::Quaterniond(std::cos(kPi / 4), 0, 0, std::sin(kPi / 4)));
  EXPECT_NEAR(saflip::core::yaw_of(q_enu_flu), kPi / 2, 1e-12);
}

TEST(Frames, GivenBodyFacingEastInNed_WhenConverted_ThenEnuOrientationIsIdentity) {
  const Eigen::Quaterniond q_ned_frd(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  expect_same_rotation(saflip::core::q_ned_frd_to_q_enu_flu(q_ned_frd), Eigen::Quaterniond::Identity());
}

TEST(Frames, GivenNoseUpTenDegreesFacingNorth_WhenConverted_ThenBodyXPointsNorthAndUp) {
  // Positive pitch about FRD y (right wing) raises the nose.
  const Eigen::Quaterniond q_ned_frd(Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitY()));
  const Eigen::Quaterniond q_enu_flu = saflip::core::q_ned_frd_to_q_enu_flu(q_ned_frd);
  expect_vec(q_enu_flu * Eigen::Vector3d::UnitX(), {0, std::cos(10 * kDeg), std::sin(10 * kDeg)});
  // Body left (FLU +y) points west when facing north.
  expect_vec(q_enu_flu * Eigen::Vector3d::UnitY(), {-1, 0, 0}, 1e-12);
}

TEST(Frames, GivenRandomAttitudes_WhenVectorsRotated_ThenBothConventionsAgree) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Quaterniond q_ned_frd = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
    const Eigen::Vector3d v_frd(n(rng), n(rng), n(rng));
    const Eigen::Quaterniond q_enu_flu = saflip::core::q_ned_frd_to_q_enu_flu(q_ned_frd);
    expect_vec(ned_to_enu(q_ned_frd * v_frd), q_enu_flu * frd_to_flu(v_frd), 1e-12);
    expect_same_rotation(saflip::core::q_enu_flu_to_q_ned_frd(q_enu_flu), q_ned_frd, 1e-12);
  }
}

TEST(Frames, GivenMavlinkWxyzArray_WhenRead_ThenEigenHoldsSameComponents) {
  // 90 degrees about z: w = cos 45 deg, z = sin 45 deg.
  const float c = static_cast<float>(std::cos(kPi / 4));
  const Eigen::Quaterniond q = saflip::core::quat_from_mavlink({c, 0.0F, 0.0F, c});
  EXPECT_NEAR(q.w(), c, 1e-7);
  EXPECT_NEAR(q.z(), c, 1e-7);
  // Eigen stores x, y, z, w: coeffs()[3] is w.
  EXPECT_NEAR(q.coeffs()[3], c, 1e-7);
  EXPECT_NEAR(q.coeffs()[2], c, 1e-7);
  const std::array<float, 4> back = saflip::core::quat_to_mavlink(q);
  EXPECT_NEAR(back[0], c, 1e-7);
  EXPECT_NEAR(back[3], c, 1e-7);
  EXPECT_FLOAT_EQ(back[1], 0.0F);
}

TEST(Frames, GivenDroneCanXyzwArray_WhenRead_ThenWIsLast) {
  const Eigen::Quaterniond q = saflip::core::quat_from_dronecan({0.5F, -0.5F, 0.5F, 0.5F});
  EXPECT_NEAR(q.w(), 0.5, 1e-7);
  EXPECT_NEAR(q.x(), 0.5, 1e-7);
  EXPECT_NEAR(q.y(), -0.5, 1e-7);
  EXPECT_NEAR(q.z(), 0.5, 1e-7);
  const std::array<float, 4> back = saflip::core::quat_to_dronecan(q);
  EXPECT_NEAR(back[0], 0.5F, 1e-7);
  EXPECT_NEAR(back[1], -0.5F, 1e-7);
  EXPECT_NEAR(back[3], 0.5F, 1e-7);
}

TEST(Frames, GivenZeroOrUnnormalisedQuaternion_WhenRead_ThenNormalisedOrIdentity) {
  expect_same_rotation(saflip::core::quat_from_mavlink({0, 0, 0, 0}), Eigen::Quaterniond::Identity());
  const Eigen::Quaterniond q = saflip::core::quat_from_mavlink({2, 0, 0, 0});
  EXPECT_NEAR(q.w(), 1.0, 1e-12);
}

TEST(Frames, GivenAnglesOutsideRange_WhenWrapped_ThenInMinusPiToPi) {
  EXPECT_NEAR(saflip::core::wrap_pi(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(saflip::core::wrap_pi(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(saflip::core::wrap_pi(kPi), -kPi, 1e-12);
  EXPECT_NEAR(saflip::core::wrap_pi(-kPi), -kPi, 1e-12);
  EXPECT_NEAR(saflip::core::wrap_pi(7.0), 7.0 - 2 * kPi, 1e-12);
  EXPECT_NEAR(saflip::core::wrap_pi(0.25), 0.25, 1e-15);
  EXPECT_NEAR(saflip::core::wrap_pi(20 * kPi + 0.1), 0.1, 1e-9);
  EXPECT_NEAR(saflip::core::wrap_two_pi(-kPi / 2), 3 * kPi / 2, 1e-12);
  EXPECT_TRUE(std::isnan(saflip::core::wrap_pi(std::nan(""))));
}

TEST(Frames, GivenNedHeadings_WhenConvertedToEnuYaw_ThenCompassPointsMap) {
  EXPECT_NEAR(saflip::core::yaw_ned_to_enu(0.0), kPi / 2, 1e-12);    // north
  EXPECT_NEAR(saflip::core::yaw_ned_to_enu(kPi / 2), 0.0, 1e-12);    // east
  EXPECT_NEAR(saflip::core::yaw_ned_to_enu(kPi), -kPi / 2, 1e-12);   // south
  EXPECT_NEAR(saflip::core::yaw_ned_to_enu(-kPi / 2), -kPi, 1e-12);  // west
  EXPECT_NEAR(saflip::core::yaw_enu_to_ned(0.0), kPi / 2, 1e-12);
}

TEST(Pose, GivenViewPose_WhenConvertedToTransform_ThenBodyAxesFollowYaw) {
  const saflip::core::ViewPose v{{1, 2, 3}, kPi / 2};
  const saflip::core::Transform T_map_base = v.to_pose().transform();
  expect_vec(T_map_base * Eigen::Vector3d(1, 0, 0), {1, 3, 3}, 1e-12);
  expect_vec(v.heading(), {0, 1, 0}, 1e-12);
  expect_vec(v.left(), {-1, 0, 0}, 1e-12);
  EXPECT_NEAR(v.to_pose().yaw_rad(), kPi / 2, 1e-12);
}

}  // namespace
