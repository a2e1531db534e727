#include "saflip/camera/camera_model.hpp"

#include <Eigen/Dense>

namespace saflip::camera {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr int kMaxNewtonIterations = 50;
// Normalised-coordinate tolerance: 1e-12 is 1e-9 px at f = 1000 px.
constexpr double kTolerance = 1e-12;

// Newton on the normalised point: radtan has no closed-form inverse.
bool unproject_radtan(const Intrinsics& cam, double xd, double yd, std::array<double, 3>& ray) {
  const double* d = cam.dist.data();
  Eigen::Vector2d x(xd, yd);
  for (int it = 0; it < kMaxNewtonIterations; ++it) {
    double fx0 = 0.0;
    double fy0 = 0.0;
    distort_radtan(d, x.x(), x.y(), fx0, fy0);
    const Eigen::Vector2d r(fx0 - xd, fy0 - yd);
    if (r.norm() < kTolerance) {
      break;
    }
    // Analytic Jacobian of distort_radtan.
    const double r2 = x.squaredNorm();
    const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    const double dradial_dr2 = d[0] + r2 * (2.0 * d[1] + 3.0 * r2 * d[4]);
    Eigen::Matrix2d J;
    J(0, 0) = radial + 2.0 * x.x() * x.x() * dradial_dr2 + 2.0 * d[2] * x.y() + 6.0 * d[3] * x.x();
    J(0, 1) = 2.0 * x.x() * x.y() * dradial_dr2 + 2.0 * d[2] * x.x() + 2.0 * d[3] * x.y();
    J(1, 0) = 2.0 * x.x() * x.y() * dradial_dr2 + 2.0 * d[2] * x.x() + 2.0 * d[3] * x.y();
    J(1, 1) = radial + 2.0 * x.y() * x.y() * dradial_dr2 + 6.0 * d[2] * x.y() + 2.0 * d[3] * x.x();
    if (!(J.determinant() > 0.0)) {
      return false;  // the distortion folds back: no unique inverse here
    }
    x -= J.inverse() * r;
    if (!x.allFinite()) {
      return false;
    }
  }
  double fx0 = 0.0;
  double fy0 = 0.0;
  distort_radtan(d, x.x(), x.y(), fx0, fy0);
  if (std::hypot(fx0 - xd, fy0 - yd) > 1e-9) {
    return false;
  }
  // Past the fold the polynomial may meet the target again from the wrong side: the radial profile
  // must still be rising where the solution lies.
  const double r2 = x.squaredNorm();
  const double slope = 1.0 + r2 * (3.0 * d[0] + r2 * (5.0 * d[1] + 7.0 * r2 * d[4]));
  if (!(slope > 0.0)) {
    return false;
  }
  const Eigen::Vector3d p = Eigen::Vector3d(x.x(), x.y(), 1.0).normalized();
  ray = {p.x(), p.y(), p.z()};
  return true;
}

// Newton on theta: theta_d(theta) is a polynomial.
bool unproject_fisheye(const Intrinsics& cam, double xd, double yd, std::array<double, 3>& ray) {
  const double* d = cam.dist.data();
  const double theta_d = std::hypot(xd, yd);
  if (theta_d < 1e-15) {
    ray = {0.0, 0.0, 1.0};
    return true;
  }
  double theta = theta_d;
  for (int it = 0; it < kMaxNewtonIterations; ++it) {
    const double t2 = theta * theta;
    const double f = theta * (1.0 + t2 * (d[0] + t2 * (d[1] + t2 * (d[2] + t2 * d[3])))) - theta_d;
    const double df = 1.0 + t2 * (3.0 * d[0] + t2 * (5.0 * d[1] + t2 * (7.0 * d[2] + 9.0 * t2 * d[3])));
    if (!(df > 0.0)) {
      return false;
    }
    const double step = f / df;
    theta -= step;
    if (std::abs(step) < kTolerance) {
      break;
    }
  }
  if (!(theta >= 0.0 && theta < kPi)) {
    return false;
  }
  const double t2 = theta * theta;
  const double residual =
      theta * (1.0 + t2 * (cam.dist[0] + t2 * (cam.dist[1] + t2 * (cam.dist[2] + t2 * cam.dist[3])))) - theta_d;
  if (std::abs(residual) > 1e-9) {
    return false;
  }
  const double s = std::sin(theta) / theta_d;
  ray = {xd * s, yd * s, std::cos(theta)};
  return true;
}

double angle_between_deg(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const Eigen::Vector3d va(a[0], a[1], a[2]);
  const Eigen::Vector3d vb(b[0], b[1], b[2]);
  return std::atan2(va.cross(vb).norm(), va.dot(vb)) * kRadToDeg;
}

}  // namespace

const char* to_string(Model m) {
  return m == Model::kFisheye ? "fisheye" : "pinhole-radtan";
}

bool unproject(const Intrinsics& cam, double u, double v, std::array<double, 3>& ray) {
  if (!(cam.fx > 0.0 && cam.fy > 0.0)) {
    return false;
  }
  const double xd = (u - cam.cx) / cam.fx;
  const double yd = (v - cam.cy) / cam.fy;
  return cam.model == Model::kFisheye ? unproject_fisheye(cam, xd, yd, ray) : unproject_radtan(cam, xd, yd, ray);
}

FieldOfView field_of_view(const Intrinsics& cam) {
  FieldOfView f;
  const double w = cam.width_px;
  const double h = cam.height_px;
  f.hfov_pinhole_deg = 2.0 * std::atan(w / (2.0 * cam.fx)) * kRadToDeg;
  f.vfov_pinhole_deg = 2.0 * std::atan(h / (2.0 * cam.fy)) * kRadToDeg;
  // The image's outer edges are half a pixel beyond the first and last pixel centres.
  std::array<double, 3> left{};
  std::array<double, 3> right{};
  std::array<double, 3> top{};
  std::array<double, 3> bottom{};
  f.raw_valid = unproject(cam, -0.5, cam.cy, left) && unproject(cam, w - 0.5, cam.cy, right) &&
                unproject(cam, cam.cx, -0.5, top) && unproject(cam, cam.cx, h - 0.5, bottom);
  if (f.raw_valid) {
    f.hfov_raw_deg = angle_between_deg(left, right);
    f.vfov_raw_deg = angle_between_deg(top, bottom);
  }
  return f;
}

}  // namespace saflip::camera
