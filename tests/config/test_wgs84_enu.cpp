// WGS84 -> ENU (rt_loop/config/wgs84_enu.hpp) against values known without it: the ellipsoid's
// published axes, an exact closed form along a parallel, the meridian's radius of curvature along
// a meridian, and round trips far from the origin. A flat-earth conversion fails the curvature
// checks (it puts a point 1 km away at z = 0, not 7.8 cm below the tangent plane).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "saflip/config/wgs84_enu.hpp"

namespace saflip::config {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kE2 = kWgs84F * (2.0 - kWgs84F);
// NIMA TR8350.2, table 3.1: WGS84's semi-minor axis, derived there from a and 1/f.
constexpr double kPublishedB_m = 6356752.3142;
// A point in the Aitik open pit, Gällivare (the shipped QGC example's origin), and others that
// stress the formulas: southern hemisphere, across the antimeridian, near a pole.
const Geodetic kAitik{67.0735 * kDeg, 20.955 * kDeg, 385.0};
const Geodetic kOrigins[] = {
    kAitik, {-23.5 * kDeg, 179.99 * kDeg, 1200.0}, {0.0, 0.0, 0.0}, {89.9 * kDeg, -45.0 * kDeg, 30.0}};

double prime_vertical_m(double lat_rad) {
  return kWgs84A_m / std::sqrt(1.0 - kE2 * std::pow(std::sin(lat_rad), 2));
}
double meridian_radius_m(double lat_rad) {
  return kWgs84A_m * (1.0 - kE2) / std::pow(1.0 - kE2 * std::pow(std::sin(lat_rad), 2), 1.5);
}

TEST(Wgs84, GivenPointsOnTheAxes_WhenConvertedToEcef_ThenThePublishedAxes) {
  EXPECT_NEAR((geodetic_to_ecef({0.0, 0.0, 0.0}) - Eigen::Vector3d(kWgs84A_m, 0, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((geodetic_to_ecef({0.0, 90.0 * kDeg, 100.0}) - Eigen::Vector3d(0, kWgs84A_m + 100.0, 0)).norm(), 0.0,
              1e-9);
  const Eigen::Vector3d pole = geodetic_to_ecef({90.0 * kDeg, 0.0, 0.0});
  EXPECT_NEAR(pole.z(), kPublishedB_m, 1e-4);
  EXPECT_NEAR(std::hypot(pole.x(), pole.y()), 0.0, 1e-9);
}

// Along a parallel the point turns about the Earth's axis on a circle of radius p = (N + h) cos(lat):
// east = p sin(dlon) exactly, and the chord drops p (1 - cos(dlon)) toward the axis, which is
// -cos(lat) of it in up and +sin(lat) in north.
TEST(Wgs84Enu, GivenAPointOneKilometreEastAlongTheParallel_WhenConverted_ThenTheCircleOfLatitudesClosedForm) {
  for (const Geodetic& o : kOrigins) {
    const EnuFrame frame(o);
    const double p = (prime_vertical_m(o.lat_rad) + o.h_m) * std::cos(o.lat_rad);
    const double dlon = std::asin(1000.0 / p);
    const Eigen::Vector3d e = frame.to_enu({o.lat_rad, o.lon_rad + dlon, o.h_m});
    const double drop_m = p * (1.0 - std::cos(dlon));
    EXPECT_NEAR(e.x(), 1000.0, 1e-6) << o.lat_rad;
    EXPECT_NEAR(e.y(), drop_m * std::sin(o.lat_rad), 1e-6) << o.lat_rad;
    EXPECT_NEAR(e.z(), -drop_m * std::cos(o.lat_rad), 1e-6) << o.lat_rad;
  }
}

// Along a meridian an arc of length s at height h has radius of curvature M + h (M the meridian's
// radius at the arc's middle): north = s - s^3 / (6 (M+h)^2), up = -s^2 / (2 (M+h)) to well below
// a micrometre at s = 1 km.
TEST(Wgs84Enu, GivenAPointOneKilometreNorthAlongTheMeridian_WhenConverted_ThenTheMeridianArc) {
  constexpr double kArc_m = 1000.0;
  for (const Geodetic& o : kOrigins) {
    if (std::abs(o.lat_rad) > 89.0 * kDeg) {
      continue;  // 1 km north of 89.9 deg crosses the pole
    }
    double dlat = kArc_m / (meridian_radius_m(o.lat_rad) + o.h_m);
    for (int i = 0; i < 4; ++i) {
      dlat = kArc_m / (meridian_radius_m(o.lat_rad + dlat / 2.0) + o.h_m);
    }
    const double r = meridian_radius_m(o.lat_rad + dlat / 2.0) + o.h_m;
    const Eigen::Vector3d e = EnuFrame(o).to_enu({o.lat_rad + dlat, o.lon_rad, o.h_m});
    EXPECT_NEAR(e.x(), 0.0, 1e-6) << o.lat_rad;
    EXPECT_NEAR(e.y(), kArc_m - std::pow(kArc_m, 3) / (6.0 * r * r), 1e-5) << o.lat_rad;
    EXPECT_NEAR(e.z(), -kArc_m * kArc_m / (2.0 * r), 1e-6) << o.lat_rad;
  }
}

TEST(Wgs84Enu, GivenTheOriginAndAPointStraightAbove_WhenConverted_ThenZeroAndHeightAlongUp) {
  for (const Geodetic& o : kOrigins) {
    const EnuFrame frame(o);
    EXPECT_NEAR(frame.to_enu(o).norm(), 0.0, 1e-8);
    EXPECT_NEAR((frame.to_enu({o.lat_rad, o.lon_rad, o.h_m + 42.0}) - Eigen::Vector3d(0, 0, 42.0)).norm(), 0.0, 1e-8);
  }
}

TEST(Wgs84Enu, GivenPointsUpTo20KilometresAway_WhenConvertedAndBack_ThenTheSamePoint) {
  for (const Geodetic& o : kOrigins) {
    const EnuFrame frame(o);
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(20e3, -15e3, 300.0), Eigen::Vector3d(-30.0, 0.0, 10.0),
                                     Eigen::Vector3d(0.0, 12e3, -900.0), Eigen::Vector3d(-7e3, -7e3, 2500.0)}) {
      const Geodetic g = frame.to_geodetic(p);
      EXPECT_NEAR((frame.to_enu(g) - p).norm(), 0.0, 1e-6) << p.transpose();
      // and the other way: geodetic -> ECEF -> geodetic
      const Geodetic back = ecef_to_geodetic(geodetic_to_ecef(g));
      EXPECT_NEAR(back.lat_rad, g.lat_rad, 1e-12);
      EXPECT_NEAR(std::remainder(back.lon_rad - g.lon_rad, 2.0 * std::numbers::pi), 0.0, 1e-12);
      EXPECT_NEAR(back.h_m, g.h_m, 1e-6);
    }
  }
}

}  // namespace
}  // namespace saflip::config
