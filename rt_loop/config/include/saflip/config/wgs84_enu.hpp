#pragma once
// WGS84 geodetic coordinates to and from a local ENU frame about an origin: how a route drawn in
// latitude and longitude (a QGroundControl plan) becomes waypoints in `map` (DESIGN 3, 8).
//
// Exact on the ellipsoid: geodetic -> ECEF -> ENU (a rotation about the origin's ECEF position),
// no flat-earth approximation, so a point 10 km from the origin lands where it is, not metres off,
// and ENU's z is height above the origin's tangent plane (a point 1 km away at the origin's height
// above the ellipsoid has z = -7.8 cm: the plane does not bend with the Earth).
//
// Heights are above the WGS84 ellipsoid. A caller whose heights are above mean sea level (AMSL) in
// both the origin and the points may pass them as they are: the geoid's height above the ellipsoid
// is then common to both and cancels, but for its change across the site (centimetres over a few
// kilometres).
//
// Pure functions: no allocation, O(1) (the inverse a fixed handful of iterations), no shared state.

#include <Eigen/Core>

namespace saflip::config {

/// WGS84's defining constants (NIMA TR8350.2): semi-major axis and flattening.
inline constexpr double kWgs84A_m = 6378137.0;
inline constexpr double kWgs84F = 1.0 / 298.257223563;

struct Geodetic {
  double lat_rad = 0.0;  // geodetic latitude, [-pi/2, pi/2]
  double lon_rad = 0.0;  // longitude, east positive
  double h_m = 0.0;      // height above the ellipsoid
};

/// Earth-centred, Earth-fixed coordinates of a geodetic point, metres.
Eigen::Vector3d geodetic_to_ecef(const Geodetic& g);
/// The inverse (latitude by fixed-point iteration from Bowring's start; sub-micrometre for points
/// within 100 km of the ellipsoid's surface). The pole's longitude is 0.
Geodetic ecef_to_geodetic(const Eigen::Vector3d& p_ecef_m);

/// A local east-north-up frame whose origin is a geodetic point (x east, y north, z up along the
/// ellipsoid's normal there). Holds the origin's ECEF position and rotation: built once, then
/// each conversion is a rotation and a translation.
class EnuFrame {
 public:
  explicit EnuFrame(const Geodetic& origin);

  [[nodiscard]] Eigen::Vector3d to_enu(const Geodetic& g) const;
  [[nodiscard]] Geodetic to_geodetic(const Eigen::Vector3d& p_enu_m) const;
  [[nodiscard]] const Geodetic& origin() const { return origin_; }

 private:
  Geodetic origin_;
  Eigen::Vector3d origin_ecef_m_;
  Eigen::Matrix3d R_enu_ecef_;  // rows: east, north, up in ECEF
};

}  // namespace saflip::config
