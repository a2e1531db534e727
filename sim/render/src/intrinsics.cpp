#include "saflip/sim/render/intrinsics.hpp"

#include <cmath>
#include <cstdio>

namespace saflip::sim {

Intrinsics Intrinsics::from_fov(double hfov_rad, double vfov_rad, int width, int height) {
  Intrinsics k;
  k.width = width;
  k.height = height;
  k.fx = 0.5 * width / std::tan(0.5 * hfov_rad);
  k.fy = 0.5 * height / std::tan(0.5 * vfov_rad);
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  return k;
}

namespace {

// Distorted normalised coordinates of undistorted (x, y) = (X/Z, Y/Z).
Eigen::Vector2d distort(const Intrinsics& k, const Eigen::Vector2d& xy) {
  const double x = xy.x();
  const double y = xy.y();
  switch (k.model) {
    case DistortionModel::kNone:
      return xy;
    case DistortionModel::kRadTan: {
      const double r2 = x * x + y * y;
      const double radial = 1.0 + r2 * (k.d[0] + r2 * (k.d[1] + r2 * k.d[4]));
      return {x * radial + 2.0 * k.d[2] * x * y + k.d[3] * (r2 + 2.0 * x * x),
              y * radial + k.d[2] * (r2 + 2.0 * y * y) + 2.0 * k.d[3] * x * y};
    }
    case DistortionModel::kEquidistant: {
      const double r = std::hypot(x, y);
      if (r < 1e-12) {
        return xy;
      }
      const double th = std::atan(r);
      const double t2 = th * th;
      const double thd = th * (1.0 + t2 * (k.d[0] + t2 * (k.d[1] + t2 * (k.d[2] + t2 * k.d[3]))));
      return xy * (thd / r);
    }
  }
  return xy;
}

}  // namespace

Eigen::Vector2d Intrinsics::project(const Eigen::Vector3d& p_cam) const {
  const Eigen::Vector2d xd = distort(*this, {p_cam.x() / p_cam.z(), p_cam.y() / p_cam.z()});
  return {fx * xd.x() + cx, fy * xd.y() + cy};
}

Eigen::Vector3d Intrinsics::ray(const Eigen::Vector2d& uv_px) const {
  const Eigen::Vector2d xd((uv_px.x() - cx) / fx, (uv_px.y() - cy) / fy);
  Eigen::Vector2d x = xd;
  if (model == DistortionModel::kEquidistant) {
    // theta_d = theta (1 + k1 theta^2 + ... + k4 theta^8): Newton on theta, then the direction.
    const double theta_d = xd.norm();
    if (theta_d < 1e-12) {
      return Eigen::Vector3d::UnitZ();
    }
    double th = theta_d;
    for (int i = 0; i < 30; ++i) {
      const double t2 = th * th;
      const double f = th * (1.0 + t2 * (d[0] + t2 * (d[1] + t2 * (d[2] + t2 * d[3])))) - theta_d;
      const double df = 1.0 + t2 * (3.0 * d[0] + t2 * (5.0 * d[1] + t2 * (7.0 * d[2] + t2 * 9.0 * d[3])));
      const double step = f / df;
      th -= step;
      if (std::abs(step) < 1e-15) {
        break;
      }
    }
    const Eigen::Vector2d dir = xd / theta_d;
    return Eigen::Vector3d(std::sin(th) * dir.x(), std::sin(th) * dir.y(), std::cos(th));
  }
  if (model == DistortionModel::kRadTan) {
    // Fixed-point iteration x <- x + (xd - distort(x)): converges for the moderate distortion of
    // inspection lenses inside their image (checked against project() in the tests).
    for (int i = 0; i < 30; ++i) {
      const Eigen::Vector2d err = xd - distort(*this, x);
      x += err;
      if (err.squaredNorm() < 1e-24) {
        break;
      }
    }
  }
  return Eigen::Vector3d(x.x(), x.y(), 1.0).normalized();
}

bool Intrinsics::valid(std::string& error) const {
  if (width < 8 || height < 8 || width > 16384 || height > 16384) {
    error =
        "image size must be 8..16384 pixels each way, got " + std::to_string(width) + " x " + std::to_string(height);
    return false;
  }
  if (!(std::isfinite(fx) && std::isfinite(fy) && fx > 0.0 && fy > 0.0 && std::isfinite(cx) && std::isfinite(cy))) {
    error = "focal lengths must be finite and positive, the principal point finite";
    return false;
  }
  for (const double v : d) {
    if (!std::isfinite(v)) {
      error = "distortion coefficients must be finite";
      return false;
    }
  }
  return true;
}

std::string Intrinsics::colmap_camera() const {
  char buf[256];
  switch (model) {
    case DistortionModel::kNone:
      std::snprintf(buf, sizeof buf, "PINHOLE %d %d %.10g %.10g %.10g %.10g", width, height, fx, fy, cx, cy);
      break;
    case DistortionModel::kRadTan:
      std::snprintf(buf, sizeof buf, "FULL_OPENCV %d %d %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g 0 0 0",
                    width, height, fx, fy, cx, cy, d[0], d[1], d[2], d[3], d[4]);
      break;
    case DistortionModel::kEquidistant:
      std::snprintf(buf, sizeof buf, "OPENCV_FISHEYE %d %d %.10g %.10g %.10g %.10g %.10g %.10g %.10g %.10g", width,
                    height, fx, fy, cx, cy, d[0], d[1], d[2], d[3]);
      break;
  }
  return buf;
}

}  // namespace saflip::sim
