#pragma once
// Camera models shared by saflip-calib (which fits them), the camera-file reader and the planner's
// field of view. Two models, both with OpenCV's conventions so a file from either tool means the
// same thing:
//  - pinhole radial-tangential ("plumb_bob"): coefficients (k1, k2, p1, p2, k3), OpenCV's order;
//  - fisheye equidistant: theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8),
//    OpenCV's cv::fisheye model and ROS's "equidistant".
// The camera frame is OpenCV's: x right, y down, z forward. Pixel (0, 0) is the centre of the
// top-left pixel.
//
// The projection is a template so Ceres can differentiate the very function the reader uses.

#include <array>
#include <cmath>
#include <string>

namespace saflip::camera {

enum class Model { kPinholeRadtan, kFisheye };

/// "pinhole-radtan" / "fisheye".
const char* to_string(Model m);

/// Intrinsics of one camera. `dist` holds (k1, k2, p1, p2, k3) for pinhole-radtan and
/// (k1, k2, k3, k4, 0) for fisheye. Plain data: no allocation.
struct Intrinsics {
  Model model = Model::kPinholeRadtan;
  int width_px = 0;
  int height_px = 0;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  std::array<double, 5> dist{};
};

/// Distorts a normalised point (x, y) = (X/Z, Y/Z) of a point in front of the camera: the
/// normalised image coordinates before the focal length and principal point. For the fisheye
/// model, pass the 3D direction through `project_direction` instead (this form needs Z > 0).
/// O(1), no allocation, any thread.
template <typename T>
void distort_radtan(const T* d, const T& x, const T& y, T& xd, T& yd) {
  const T r2 = x * x + y * y;
  const T radial = T(1.0) + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  xd = x * radial + T(2.0) * d[2] * x * y + d[3] * (r2 + T(2.0) * x * x);
  yd = y * radial + d[2] * (r2 + T(2.0) * y * y) + T(2.0) * d[3] * x * y;
}

/// Fisheye equidistant distortion of the direction (X, Y, Z) (Z may be <= 0 for lenses past 180
/// degrees); writes the distorted normalised coordinates. O(1), no allocation, any thread.
template <typename T>
void distort_fisheye(const T* d, const T& X, const T& Y, const T& Z, T& xd, T& yd) {
  using std::atan2;
  using std::sqrt;
  const T rho2 = X * X + Y * Y;
  // On the axis theta_d / rho tends to 1 / Z; sqrt's derivative at 0 would be infinite.
  if (rho2 < T(1e-24)) {
    xd = X / Z;
    yd = Y / Z;
    return;
  }
  const T rho = sqrt(rho2);
  const T theta = atan2(rho, Z);
  const T t2 = theta * theta;
  const T theta_d = theta * (T(1.0) + t2 * (d[0] + t2 * (d[1] + t2 * (d[2] + t2 * d[3]))));
  xd = theta_d * X / rho;
  yd = theta_d * Y / rho;
}

/// Pixel of the camera-frame point p = (X, Y, Z). `k` = (fx, fy, cx, cy), `d` = the model's
/// coefficients. Returns false (and leaves u, v untouched) for a pinhole point not in front of the
/// camera. O(1), no allocation, any thread.
template <typename T>
bool project(Model model, const T* k, const T* d, const T* p, T& u, T& v) {
  T xd;
  T yd;
  if (model == Model::kFisheye) {
    distort_fisheye(d, p[0], p[1], p[2], xd, yd);
  } else {
    if (!(p[2] > T(0.0))) {
      return false;
    }
    distort_radtan(d, p[0] / p[2], p[1] / p[2], xd, yd);
  }
  u = k[0] * xd + k[2];
  v = k[1] * yd + k[3];
  return true;
}

/// Unit ray (camera frame) through pixel (u, v): the inverse of `project`, by Newton's method
/// (radtan: on the normalised point, fisheye: on theta). Returns false when the model cannot be
/// inverted there (the distortion polynomial folds back) - the pixel lies outside the model's
/// valid image. O(iterations), no allocation, any thread.
bool unproject(const Intrinsics& cam, double u, double v, std::array<double, 3>& ray);

/// Both field-of-view definitions (the calibration note's caveat, DESIGN 8):
///  - pinhole: 2 atan(w / 2 fx) and 2 atan(h / 2 fy), right only for an image undistorted with the
///    same K (what many tools print);
///  - raw: the angle between the rays through the raw image's left and right edge (top and bottom)
///    on the lines through the principal point, through the distortion: what the camera sees.
struct FieldOfView {
  double hfov_pinhole_deg = 0.0;
  double vfov_pinhole_deg = 0.0;
  double hfov_raw_deg = 0.0;
  double vfov_raw_deg = 0.0;
  bool raw_valid = false;  ///< false when an edge pixel could not be unprojected
};

/// O(1), no allocation, any thread.
FieldOfView field_of_view(const Intrinsics& cam);

}  // namespace saflip::camera
