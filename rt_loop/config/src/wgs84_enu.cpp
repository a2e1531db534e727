#include "saflip/config/wgs84_enu.hpp"

#include <cmath>

namespace saflip::config {
namespace {

constexpr double kB_m = kWgs84A_m * (1.0 - kWgs84F);                // semi-minor axis
constexpr double kE2 = kWgs84F * (2.0 - kWgs84F);                   // first eccentricity squared
constexpr double kEp2 = kE2 / ((1.0 - kWgs84F) * (1.0 - kWgs84F));  // second eccentricity squared
// Each fixed-point step shrinks the latitude's error by about e^2 (0.0067); Bowring's start is
// already within micrometres near the surface, so three steps leave rounding only.
constexpr int kLatitudeIterations = 3;

// Prime-vertical radius of curvature at a latitude whose sine is `s`.
double prime_vertical_m(double s) {
  return kWgs84A_m / std::sqrt(1.0 - kE2 * s * s);
}

}  // namespace

Eigen::Vector3d geodetic_to_ecef(const Geodetic& g) {
  const double s = std::sin(g.lat_rad);
  const double c = std::cos(g.lat_rad);
  const double n = prime_vertical_m(s);
  return {(n + g.h_m) * c * std::cos(g.lon_rad), (n + g.h_m) * c * std::sin(g.lon_rad), (n * (1.0 - kE2) + g.h_m) * s};
}

Geodetic ecef_to_geodetic(const Eigen::Vector3d& p_ecef_m) {
  const double x = p_ecef_m.x();
  const double y = p_ecef_m.y();
  const double z = p_ecef_m.z();
  const double p = std::hypot(x, y);
  Geodetic g;
  g.lon_rad = std::atan2(y, x);
  // Bowring (1976): the parametric latitude of the point's foot, then one closed-form step.
  const double theta = std::atan2(z * kWgs84A_m, p * kB_m);
  const double st = std::sin(theta);
  const double ct = std::cos(theta);
  double lat = std::atan2(z + kEp2 * kB_m * st * st * st, p - kE2 * kWgs84A_m * ct * ct * ct);
  double h = 0.0;
  for (int i = 0; i < kLatitudeIterations; ++i) {
    const double s = std::sin(lat);
    const double n = prime_vertical_m(s);
    // The height along the normal; this form has no 1/cos(lat), so it holds at the poles too.
    h = p * std::cos(lat) + z * s - kWgs84A_m * kWgs84A_m / n;
    lat = std::atan2(z, p * (1.0 - kE2 * n / (n + h)));
  }
  const double s = std::sin(lat);
  g.lat_rad = lat;
  g.h_m = p * std::cos(lat) + z * s - kWgs84A_m * kWgs84A_m / prime_vertical_m(s);
  return g;
}

EnuFrame::EnuFrame(const Geodetic& origin) : origin_(origin), origin_ecef_m_(geodetic_to_ecef(origin)) {
  const double sl = std::sin(origin.lat_rad);
  const double cl = std::cos(origin.lat_rad);
  const double so = std::sin(origin.lon_rad);
  const double co = std::cos(origin.lon_rad);
  R_enu_ecef_ << -so, co, 0.0,  // east
      -sl * co, -sl * so, cl,   // north
      cl * co, cl * so, sl;     // up: the ellipsoid's normal at the origin
}

Eigen::Vector3d EnuFrame::to_enu(const Geodetic& g) const {
  return R_enu_ecef_ * (geodetic_to_ecef(g) - origin_ecef_m_);
}

Geodetic EnuFrame::to_geodetic(const Eigen::Vector3d& p_enu_m) const {
  return ecef_to_geodetic(origin_ecef_m_ + R_enu_ecef_.transpose() * p_enu_m);
}

}  // namespace saflip::config
