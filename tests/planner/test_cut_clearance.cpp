// cut_clear_height_m: the lowest camera height from which the cut surface (a crest transition's
// berm) is either below the image or at least d_view away, on planes whose answer is geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "saflip/core/cut_clearance.hpp"
#include "saflip/core/frames.hpp"
#include "scene.hpp"

namespace {

using Eigen::Vector2d;
using saflip::core::cut_clear_height_m;
using saflip::core::Transform;
using saflip::core::ViewParams;

constexpr double kDeg = M_PI / 180.0;
const ViewParams kView{};  // d_view 20 m, 69.4 x 45 deg

double clear(const saflip::test::Scene& s, const Vector2d& xy, double heading_rad, double cut_z_m,
             const Transform& T = Transform::Identity()) {
  return cut_clear_height_m(s.points, T, xy, heading_rad, kView, cut_z_m);
}

TEST(CutClearance, GivenAFlatBermAheadFromNearToFar_WhenAsked_ThenTheBottomRayMeetsItAtDView) {
  // The berm z = 12 from 5 to 40 m ahead (+x): the binding point is where the bottom edge of the
  // image is d_view away, d_view cos(beta/2) ahead, and the height is d_view sin(beta/2) above it.
  const auto berm = saflip::test::plane_z(12.0F, 5.0F, 40.0F, -20.0F, 20.0F, 0.05F);
  EXPECT_NEAR(clear(berm, Vector2d(0, 0), 0.0, 13.0), 12.0 + 20.0 * std::sin(22.5 * kDeg), 0.03);
}

TEST(CutClearance, GivenABermBeginningBeyondTheBottomRaysReach_WhenAsked_ThenItsNearEdgeIsDViewAway) {
  // From 19 m on: the image's bottom edge would meet it nearer than 19 m, so the near edge binds
  // on the distance alone, sqrt(20^2 - 19^2) above it.
  const auto berm = saflip::test::plane_z(12.0F, 19.0F, 40.0F, -1.0F, 1.0F, 0.05F);
  EXPECT_NEAR(clear(berm, Vector2d(0, 0), 0.0, 13.0), 12.0 + std::sqrt(20.0 * 20.0 - 19.0 * 19.0), 0.02);
}

TEST(CutClearance, GivenPointsAboveTheCutBehindOrBesideTheImageOrFarInPlan_WhenAsked_ThenNothingConstrains) {
  const double inf = -std::numeric_limits<double>::infinity();
  const auto berm = saflip::test::plane_z(12.0F, 5.0F, 40.0F, -1.0F, 1.0F, 0.25F);
  EXPECT_EQ(clear(berm, Vector2d(0, 0), 0.0, 12.0), inf);          // at the cut: not below it
  EXPECT_EQ(clear(berm, Vector2d(0, 0), M_PI, 13.0), inf);         // behind the camera
  EXPECT_EQ(clear(berm, Vector2d(0, 0), 90.0 * kDeg, 13.0), inf);  // beside: outside the 69.4 deg
  EXPECT_EQ(clear(berm, Vector2d(-20.5, 0), 0.0, 13.0), inf);      // all of it 25.5 m away in plan
  EXPECT_EQ(clear(saflip::test::no_return(), Vector2d(0, 0), 0.0, 13.0), inf);
}

TEST(CutClearance, GivenABumpOnTheBerm_WhenAsked_ThenTheImageRisesAboveIt) {
  // A 0.8 m bump at 18 m ahead, near where the bottom edge meets the flat berm (18.5 m).
  const auto flat = saflip::test::plane_z(12.0F, 5.0F, 40.0F, -10.0F, 10.0F, 0.25F);
  const auto bumped = saflip::test::join(flat, saflip::test::single_point(Eigen::Vector3f(18.0F, 3.0F, 12.8F)));
  const double need = std::min(18.0 * std::tan(22.5 * kDeg), std::sqrt(400.0 - 18.0 * 18.0 - 9.0));
  EXPECT_NEAR(clear(bumped, Vector2d(0, 0), 0.0, 13.0), 12.8 + need, 1e-4);
  EXPECT_GT(clear(bumped, Vector2d(0, 0), 0.0, 13.0), clear(flat, Vector2d(0, 0), 0.0, 13.0) + 0.3);
}

TEST(CutClearance, GivenTheScanInARotatedSensorFrame_WhenAsked_ThenTheAnswerIsTheMapOnes) {
  const auto map = saflip::test::plane_z(12.0F, 5.0F, 40.0F, -20.0F, 20.0F, 0.25F);
  Transform T_map_sensor = Transform::Identity();
  T_map_sensor.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1.0, 0.5).normalized()));
  T_map_sensor.pretranslate(Eigen::Vector3d(3.0, -2.0, 15.0));
  saflip::test::Scene sensor = map;
  const Transform T_sensor_map = T_map_sensor.inverse();
  for (Eigen::Vector3f& p : sensor.points) {
    p = (T_sensor_map * p.cast<double>()).cast<float>();
  }
  const Vector2d xy(1.0, 0.5);
  EXPECT_NEAR(clear(sensor, xy, 0.1, 13.0, T_map_sensor), clear(map, xy, 0.1, 13.0), 1e-3);
}

TEST(CutClearance, GivenNonFiniteArguments_WhenAsked_ThenNaNAndNonFinitePointsAreSkipped) {
  const auto berm = saflip::test::plane_z(12.0F, 5.0F, 40.0F, -1.0F, 1.0F, 0.25F);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(clear(berm, Vector2d(nan, 0), 0.0, 13.0)));
  EXPECT_TRUE(std::isnan(clear(berm, Vector2d(0, 0), nan, 13.0)));
  EXPECT_TRUE(std::isnan(clear(berm, Vector2d(0, 0), 0.0, nan)));
  Transform bad = Transform::Identity();
  bad.translation().x() = nan;
  EXPECT_TRUE(std::isnan(clear(berm, Vector2d(0, 0), 0.0, 13.0, bad)));
  const auto with_nan = saflip::test::join(berm, saflip::test::no_return());
  EXPECT_EQ(clear(with_nan, Vector2d(0, 0), 0.0, 13.0), clear(berm, Vector2d(0, 0), 0.0, 13.0));
}

}  // namespace
