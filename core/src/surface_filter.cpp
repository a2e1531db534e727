#include "saflip/core/surface_filter.hpp"

#include <cmath>
#include <limits>
#include <new>

namespace saflip::core {

SurfaceFilter SurfaceFilter::from(const FilterParams& f, const ViewParams& v) {
  SurfaceFilter s;
  s.keep_all = f.mode == FilterMode::kNone;
  const double half_h = v.hfov_rad / 2.0 + f.margin_rad;
  const double half_v = v.vfov_rad / 2.0 + f.margin_rad;
  s.cos_h = static_cast<float>(std::cos(half_h));
  const double tan_v = std::tan(half_v);
  s.tan2_v = static_cast<float>(tan_v * tan_v);
  s.range_min2 = static_cast<float>(f.range_min_m * f.range_min_m);
  s.range_max2 = static_cast<float>(f.range_max_m * f.range_max_m);
  s.ground_band_m = static_cast<float>(f.ground_band_m);
  return s;
}

bool SurfaceFilter::keep(const Eigen::Vector3f& r, const Eigen::Vector2f& h) const {
  if (keep_all) {
    return true;
  }
  const float rxy2 = r.x() * r.x() + r.y() * r.y();
  const float r2 = rxy2 + r.z() * r.z();
  const float along = r.x() * h.x() + r.y() * h.y();
  // Horizontal cone: along / |r_xy| >= cos_h, with along > 0 (squared form avoids the sqrt).
  const bool in_h = along > 0.0F && along * along >= cos_h * cos_h * rxy2;
  // Vertical cone: |r.z| <= tan_v |r_xy|.
  const bool in_v = r.z() * r.z() <= tan2_v * rxy2;
  const bool in_range = r2 >= range_min2 && r2 <= range_max2;
  const bool above_band = ground_band_m <= 0.0F || r.z() >= -ground_band_m;
  return in_h && in_v && in_range && above_band;
}

bool ScanProcessor::init(std::uint32_t max_points) {
  if (max_points == 0) {
    return false;
  }
  all_.reset(new (std::nothrow) Eigen::Vector3f[max_points]);
  surface_.reset(new (std::nothrow) Eigen::Vector3f[max_points]);
  if (!all_ || !surface_) {
    all_.reset();
    surface_.reset();
    return false;
  }
  capacity_ = max_points;
  size_ = rings_ = columns_ = finite_ = kept_ = 0;
  return true;
}

bool ScanProcessor::process(std::span<const Eigen::Vector3f> points_sensor, std::uint32_t rings,
                            std::uint32_t columns, const Transform& T_map_sensor, const ViewPose& vehicle,
                            const ViewParams& view, const FilterParams& filter) {
  const std::uint64_t n = static_cast<std::uint64_t>(rings) * columns;
  if (capacity_ == 0 || n == 0 || n > capacity_ || points_sensor.size() != n) {
    size_ = rings_ = columns_ = finite_ = kept_ = 0;
    ++refused_;
    return false;
  }
  size_ = static_cast<std::uint32_t>(n);
  rings_ = rings;
  columns_ = columns;
  const Eigen::Matrix3f R = T_map_sensor.linear().cast<float>();
  const Eigen::Vector3f t = T_map_sensor.translation().cast<float>();
  const Eigen::Vector3f x = vehicle.p_map_m.cast<float>();
  const double heading = vehicle.yaw_rad + view.camera_yaw_rad;
  const Eigen::Vector2f h(static_cast<float>(std::cos(heading)), static_cast<float>(std::sin(heading)));
  const SurfaceFilter f = SurfaceFilter::from(filter, view);
  const Eigen::Vector3f nan_point = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());

  std::uint32_t finite = 0;
  std::uint32_t kept = 0;
  Eigen::Vector3f* all = all_.get();
  Eigen::Vector3f* surface = surface_.get();
  for (std::uint32_t i = 0; i < size_; ++i) {
    const Eigen::Vector3f& ps = points_sensor[i];
    // A NaN coordinate propagates through the transform, so the sum test catches every kind.
    const Eigen::Vector3f p = R * ps + t;
    all[i] = p;
    const bool is_finite = std::isfinite(p.x() + p.y() + p.z());
    const bool k = is_finite && f.keep(p - x, h);
    finite += is_finite ? 1U : 0U;
    kept += k ? 1U : 0U;
    surface[i] = k ? p : nan_point;
  }
  finite_ = finite;
  kept_ = kept;
  return true;
}

}  // namespace saflip::core
