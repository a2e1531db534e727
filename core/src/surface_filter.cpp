#include "saflip/core/surface_filter.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <new>

namespace saflip::core {
namespace {

constexpr std::uint32_t kNanBits = std::bit_cast<std::uint32_t>(std::numeric_limits<float>::quiet_NaN());

struct BlockConstants {
  // The filter runs in the sensor frame: distances and angles do not change under a rigid
  // transform, so the vehicle position, the camera heading and `up` are moved into the sensor
  // frame once per scan instead of moving every point into map. Only kept points are transformed.
  float x[3]{};   // vehicle position, sensor frame
  float h[3]{};   // horizontal camera heading, sensor frame
  float up[3]{};  // map up, sensor frame
  SurfaceFilter f;
};

struct Block {
  static constexpr std::uint32_t kSize = 64;
  alignas(64) float sx[kSize], sy[kSize], sz[kSize];
  alignas(64) std::uint32_t keep[kSize];    // all ones when kept, else 0
  alignas(64) std::uint32_t finite[kSize];  // 1 when finite
};

// The surface-of-interest tests (DESIGN 4.3), SoA and branch-free so the compiler vectorises the
// loop. Same tests as SurfaceFilter::keep; a NaN coordinate fails every comparison.
inline void filter_block_body(Block& b, std::uint32_t n, const BlockConstants& k) {
  const SurfaceFilter& f = k.f;
  const std::uint32_t keep_all = f.keep_all ? 1U : 0U;
  for (std::uint32_t i = 0; i < n; ++i) {
    const float sum = b.sx[i] + b.sy[i] + b.sz[i];
    const std::uint32_t is_finite = static_cast<std::uint32_t>((sum - sum) == 0.0F);  // not NaN, not inf
    const float rx = b.sx[i] - k.x[0];
    const float ry = b.sy[i] - k.x[1];
    const float rz = b.sz[i] - k.x[2];
    const float r2 = rx * rx + ry * ry + rz * rz;
    const float up = rx * k.up[0] + ry * k.up[1] + rz * k.up[2];
    const float rxy2 = r2 - up * up;
    const float along = rx * k.h[0] + ry * k.h[1] + rz * k.h[2];
    const std::uint32_t in_cone =
        static_cast<std::uint32_t>(along > 0.0F) & static_cast<std::uint32_t>(along * along >= f.cos2_h * rxy2) &
        static_cast<std::uint32_t>(up * up <= f.tan2_v * rxy2) & static_cast<std::uint32_t>(r2 >= f.range_min2) &
        static_cast<std::uint32_t>(r2 <= f.range_max2) & static_cast<std::uint32_t>(up >= f.ground_floor_m);
    const std::uint32_t keep = is_finite & (keep_all | in_cone);
    b.finite[i] = is_finite;
    b.keep[i] = 0U - keep;
  }
}

// The same loop compiled twice: for the baseline x86-64 (SSE2) and for AVX2, picked at run time
// (the NUC has AVX2; the build targets the baseline). Neither copy may fuse a multiply-add:
// target("avx2") does not enable FMA, and without FMA neither GCC (-std=c++20 sets
// -ffp-contract=off) nor clang (-ffp-contract=on contracts only into FMA instructions) can, so
// both give identical results. Adding "fma" to the target would break that.
void filter_block_generic(Block& b, std::uint32_t n, const BlockConstants& k) {
  filter_block_body(b, n, k);
}
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SAFLIP_FILTER_AVX2 1
__attribute__((target("avx2"))) void filter_block_avx2(Block& b, std::uint32_t n, const BlockConstants& k) {
  filter_block_body(b, n, k);
}
#endif

bool cpu_has_avx2() {
#ifdef SAFLIP_FILTER_AVX2
  return __builtin_cpu_supports("avx2") != 0;
#else
  return false;
#endif
}

void filter_block(Block& b, std::uint32_t n, const BlockConstants& k, bool avx2) {
#ifdef SAFLIP_FILTER_AVX2
  if (avx2) {
    filter_block_avx2(b, n, k);
    return;
  }
#endif
  (void)avx2;
  filter_block_generic(b, n, k);
}

// Floor rejection (DESIGN 4.3): the organised scan gives the surface's slope along a column for
// the price of two neighbour reads. A column of a spinning LiDAR sweeps a (nearly) vertical plane,
// which cuts a face of angle theta in a line at least theta steep, and a floor or berm in a line
// about as flat as the floor: so the line through the rings `stride` below and above a point tells
// a floor from a face of any angle the family has (55-80 deg), whatever the azimuth.
constexpr std::uint32_t kRingsPerStride = 16;  // stride 1 for a VLP-16, 8 for a 128-ring Ouster

struct FloorTest {
  bool on = false;
  float tan2_slope = 0.0F;  // tan^2 of the steepest slope that is still floor
  float below_m = 0.0F;     // only points at least this far below the vehicle are tested
  std::uint32_t stride = 1;
  Eigen::Vector3f x = Eigen::Vector3f::Zero();  // vehicle, sensor frame
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
};

// True when the point at ring r of a column lies below the vehicle on a surface flatter than the
// floor slope. A neighbour without a return (NaN) is replaced by the point itself (one-sided); with
// neither, or a degenerate line, the point is not floor. O(1), no allocation.
bool is_floor(const Eigen::Vector3f* column, std::uint32_t rings, std::uint32_t r, const FloorTest& f) {
  const Eigen::Vector3f& p = column[r];
  if (!((p - f.x).dot(f.up) < -f.below_m)) {
    return false;
  }
  const Eigen::Vector3f* lo = &column[r >= f.stride ? r - f.stride : 0U];
  const Eigen::Vector3f* hi = &column[r + f.stride < rings ? r + f.stride : rings - 1U];
  if (!lo->allFinite()) {
    lo = &p;
  }
  if (!hi->allFinite()) {
    hi = &p;
  }
  const Eigen::Vector3f line = *hi - *lo;
  const float rise = line.dot(f.up);
  const float run2 = line.squaredNorm() - rise * rise;
  return run2 > 1e-6F && rise * rise < f.tan2_slope * run2;
}

}  // namespace

SurfaceFilter SurfaceFilter::from(const FilterParams& f, const ViewParams& v) {
  SurfaceFilter s;
  s.keep_all = f.mode == FilterMode::kNone;
  const double half_h = v.hfov_rad / 2.0 + f.margin_rad;
  const double half_v = v.vfov_rad / 2.0 + f.margin_rad;
  const double cos_h = std::cos(half_h);
  s.cos2_h = static_cast<float>(cos_h * cos_h);
  const double tan_v = std::tan(half_v);
  s.tan2_v = static_cast<float>(tan_v * tan_v);
  s.range_min2 = static_cast<float>(f.range_min_m * f.range_min_m);
  s.range_max2 = static_cast<float>(f.range_max_m * f.range_max_m);
  s.ground_floor_m =
      f.ground_band_m > 0.0 ? static_cast<float>(-f.ground_band_m) : -std::numeric_limits<float>::infinity();
  return s;
}

bool ScanProcessor::init(std::uint32_t max_points) {
  if (max_points == 0) {
    return false;
  }
  surface_.reset(new (std::nothrow) Eigen::Vector3f[max_points]);
  if (!surface_) {
    return false;
  }
  capacity_ = max_points;
  avx2_ = cpu_has_avx2();
  size_ = rings_ = columns_ = surface_columns_ = finite_ = kept_ = non_finite_ = 0;
  near_floor_top_z_m_ = std::numeric_limits<float>::quiet_NaN();
  return true;
}

bool ScanProcessor::process(std::span<const Eigen::Vector3f> points_sensor, std::uint32_t rings, std::uint32_t columns,
                            const Transform& T_map_sensor, const ViewPose& vehicle, const ViewParams& view,
                            const FilterParams& filter) {
  const std::uint64_t n = static_cast<std::uint64_t>(rings) * columns;
  const bool pose_finite = T_map_sensor.matrix().allFinite() && vehicle.p_map_m.allFinite() &&
                           std::isfinite(vehicle.yaw_rad) && std::isfinite(view.camera_yaw_rad);
  if (capacity_ == 0 || n == 0 || n > capacity_ || points_sensor.size() != n || !pose_finite) {
    size_ = rings_ = columns_ = surface_columns_ = finite_ = kept_ = floor_ = 0;
    near_floor_top_z_m_ = std::numeric_limits<float>::quiet_NaN();
    ++refused_;
    return false;
  }
  rings_ = rings;
  columns_ = columns;
  // The filter runs on blocks of points laid out as separate x, y, z arrays: that loop has no
  // branch and unit strides, so the compiler vectorises it. Columns that keep nothing (most of a
  // spinning LiDAR's, outside the view cone) are never transformed or written.
  const Eigen::Matrix3f R = T_map_sensor.linear().cast<float>();
  const Eigen::Vector3f t = T_map_sensor.translation().cast<float>();
  const double heading = vehicle.yaw_rad + view.camera_yaw_rad;
  const Eigen::Vector3f h_map(static_cast<float>(std::cos(heading)), static_cast<float>(std::sin(heading)), 0.0F);
  const Eigen::Vector3f x_sensor = R.transpose() * (vehicle.p_map_m.cast<float>() - t);
  const Eigen::Vector3f h_sensor = R.transpose() * h_map;
  const Eigen::Vector3f up_sensor = R.transpose() * Eigen::Vector3f::UnitZ();
  BlockConstants k;
  for (int i = 0; i < 3; ++i) {
    k.x[i] = x_sensor(i);
    k.h[i] = h_sensor(i);
    k.up[i] = up_sensor(i);
  }
  k.f = SurfaceFilter::from(filter, view);

  FloorTest floor;
  floor.on = filter.mode == FilterMode::kCone && filter.floor_slope_max_rad > 0.0;
  floor.tan2_slope = static_cast<float>(std::tan(filter.floor_slope_max_rad) * std::tan(filter.floor_slope_max_rad));
  floor.below_m = static_cast<float>(filter.floor_min_below_m);
  floor.stride = std::max(1U, rings / kRingsPerStride);
  floor.x = x_sensor;
  floor.up = up_sensor;
  std::uint32_t floor_points = 0;
  const float near_floor_r2 = static_cast<float>(view.d_view_m * view.d_view_m);
  float near_floor_top_z = -std::numeric_limits<float>::infinity();

  Block b{};  // zeroed once per scan (1.3 KB), so lanes past a short block's end are defined too
  std::uint32_t finite = 0;
  std::uint32_t kept = 0;
  std::uint32_t out_columns = 0;
  const Eigen::Vector3f* in = points_sensor.data();
  for (std::uint32_t c = 0; c < columns; ++c) {
    const Eigen::Vector3f* src = in + std::size_t{c} * rings;
    Eigen::Vector3f* dst = surface_.get() + std::size_t{out_columns} * rings;
    std::uint32_t column_kept = 0;
    for (std::uint32_t r0 = 0; r0 < rings; r0 += Block::kSize) {
      const std::uint32_t m = std::min(Block::kSize, rings - r0);
      for (std::uint32_t i = 0; i < m; ++i) {
        b.sx[i] = src[r0 + i].x();
        b.sy[i] = src[r0 + i].y();
        b.sz[i] = src[r0 + i].z();
      }
      filter_block(b, m, k, avx2_);
      std::uint32_t block_kept = 0;
      for (std::uint32_t i = 0; i < m; ++i) {
        block_kept += b.keep[i] & 1U;
        finite += b.finite[i];
      }
      if (block_kept == 0 && column_kept == 0) {
        continue;  // nothing of this column so far: no need to write (the slot may be reused)
      }
      if (column_kept == 0 && r0 > 0) {
        // The first kept block of a column that skipped earlier blocks: those rows are NaN.
        for (std::uint32_t i = 0; i < r0; ++i) {
          dst[i] = Eigen::Vector3f::Constant(std::bit_cast<float>(kNanBits));
        }
      }
      block_kept = 0;
      for (std::uint32_t i = 0; i < m; ++i) {
        bool on_floor = false;
        if (floor.on && (b.keep[i] & 1U) != 0U && is_floor(src, rings, r0 + i, floor)) {
          b.keep[i] = 0U;
          ++floor_points;
          on_floor = true;
        }
        const Eigen::Vector3f p = R * src[r0 + i] + t;
        if (on_floor && (src[r0 + i] - x_sensor).squaredNorm() < near_floor_r2) {
          near_floor_top_z = std::max(near_floor_top_z, p.z());
        }
        // A finite sensor point can still overflow in map (a corrupt 1e38 return with the filter
        // off): it is dropped here and counted, so no non-finite point reaches the surface set.
        const std::uint32_t overflowed = (b.keep[i] & 1U) & static_cast<std::uint32_t>(!p.allFinite());
        non_finite_ += overflowed;
        const std::uint32_t keep_bits = b.keep[i] & (0U - (1U - overflowed));
        block_kept += keep_bits & 1U;
        const auto select = [keep_bits](float v) {
          return std::bit_cast<float>((std::bit_cast<std::uint32_t>(v) & keep_bits) | (kNanBits & ~keep_bits));
        };
        dst[r0 + i] = Eigen::Vector3f(select(p.x()), select(p.y()), select(p.z()));
      }
      column_kept += block_kept;
    }
    kept += column_kept;
    out_columns += column_kept > 0 ? 1U : 0U;
  }
  surface_columns_ = out_columns;
  size_ = out_columns * rings;
  finite_ = finite;
  kept_ = kept;
  floor_ = floor_points;
  near_floor_top_z_m_ = std::isfinite(near_floor_top_z) ? near_floor_top_z : std::numeric_limits<float>::quiet_NaN();
  return true;
}

}  // namespace saflip::core
