#include "saflip/core/surface_filter.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <new>

#include "packed_xyz_sse.hpp"

namespace saflip::core {
namespace {

constexpr std::uint32_t kNanBits = std::bit_cast<std::uint32_t>(std::numeric_limits<float>::quiet_NaN());

struct BlockConstants {
  // The filter runs in the sensor frame: distances and angles do not change under a rigid
  // transform, so the vehicle position, the camera heading and `up` are moved into the sensor
  // frame once per scan instead of moving every point into map. Only kept points are transformed.
  float x[3]{};                 // vehicle position, sensor frame
  float h[3]{};                 // heading of the (widened) cone's axis, sensor frame
  float hn[3]{};                // the camera's own heading, sensor frame
  float narrow_cos2_h = 0.0F;   // cos^2 of the camera's own horizontal half-angle + margin
  float ahead_lowest_m = 0.0F;  // lowest r.z kept outside the camera's own cone (-inf: no widening)
  float up[3]{};                // map up, sensor frame
  float floor_below_m = 0.0F;   // FloorTest::below_m: kept points lower than this may be floor
  SurfaceFilter f;
};

// What the filter says about one block: bit i for point i.
struct BlockMasks {
  std::uint64_t keep = 0;
  // Kept points far enough below the vehicle for the floor test (is_floor's own first test, in
  // its own arithmetic): only these need their column's slope.
  std::uint64_t low = 0;
};

constexpr std::uint32_t kBlockSize = 64;  // rings per block (one bit each in a block's mask)
static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "the block loops read points as packed xyz floats");

// Bits set in a block's mask. std::popcount is a libgcc call on x86-64's baseline (no POPCNT):
// this is the same count inline.
constexpr std::uint32_t count_bits(std::uint64_t v) {
  v = v - ((v >> 1) & 0x5555555555555555ULL);
  v = (v & 0x3333333333333333ULL) + ((v >> 2) & 0x3333333333333333ULL);
  v = (v + (v >> 4)) & 0x0F0F0F0F0F0F0F0FULL;
  return static_cast<std::uint32_t>((v * 0x0101010101010101ULL) >> 56);
}

// The surface-of-interest tests (DESIGN 4.3) on one point of the scan, sensor frame. Same tests
// as SurfaceFilter::keep; a NaN coordinate fails every comparison. `finite` is set when no
// coordinate is NaN or inf. The SSE loop below computes exactly these operations in the same
// order, four points at a time, so a point gets the same verdict whichever path tests it.
inline bool keep_point(float sx, float sy, float sz, const BlockConstants& k, bool& finite) {
  const SurfaceFilter& f = k.f;
  const float sum = sx + sy + sz;
  finite = (sum - sum) == 0.0F;
  const float rx = sx - k.x[0];
  const float ry = sy - k.x[1];
  const float rz = sz - k.x[2];
  const float r2 = rx * rx + ry * ry + rz * rz;
  const float up = rx * k.up[0] + ry * k.up[1] + rz * k.up[2];
  const float rxy2 = r2 - up * up;
  const float along = rx * k.h[0] + ry * k.h[1] + rz * k.h[2];
  const float along_n = rx * k.hn[0] + ry * k.hn[1] + rz * k.hn[2];
  const bool in_view = (along_n > 0.0F) & (along_n * along_n >= k.narrow_cos2_h * rxy2);
  const bool in_cone = (along > 0.0F) & (along * along >= f.cos2_h * rxy2) & (up * up <= f.tan2_v * rxy2) &
                       (in_view | (up >= k.ahead_lowest_m)) & (r2 >= f.range_min2) & (r2 <= f.range_max2) &
                       (up >= f.ground_floor_m);
  return finite & (f.keep_all | in_cone);
}

// Eigen's R * p + t for one point, in Eigen's own order (a row times p is r0 p0 + (r1 p1 + r2 p2)),
// so that the SSE lanes below, which must repeat the expression, stay bit-identical to it.
inline Eigen::Vector3f to_map(const Eigen::Matrix3f& R, const Eigen::Vector3f& t, const float* xyz) {
  return R * Eigen::Vector3f(xyz[0], xyz[1], xyz[2]) + t;
}

// Writes one point of a block that keeps something: in map when kept, else NaN. A finite sensor
// point can still overflow in map (a corrupt 1e38 return with the filter off): it is dropped (the
// caller counts it), so no non-finite point reaches the surface set. Returns true when written.
inline bool write_point(const float* xyz, bool keep, const Eigen::Matrix3f& R, const Eigen::Vector3f& t, float* out) {
  const Eigen::Vector3f p = to_map(R, t, xyz);
  const bool written = keep & p.allFinite();
  for (int a = 0; a < 3; ++a) {
    out[a] = written ? p[a] : std::bit_cast<float>(kNanBits);
  }
  return written;
}

// Tests the `n` (<= 64) points of a block (packed xyz floats, straight from the scan: no copy)
// and returns their masks; adds the finite points to `finite`. Four points per step with SSE2
// (x86-64's baseline, so every x86 build runs this path), with one branch per step; other targets
// and the last n % 4 points use keep_point, the same operations one point at a time. O(n).
BlockMasks filter_block(const float* xyz, std::uint32_t n, const BlockConstants& k, std::uint32_t& finite) {
  BlockMasks out;
  std::uint64_t is_finite = 0;
  std::uint32_t i = 0;
#if defined(__SSE2__)
  const SurfaceFilter& f = k.f;
  const __m128 kx = _mm_set1_ps(k.x[0]), ky = _mm_set1_ps(k.x[1]), kz = _mm_set1_ps(k.x[2]);
  const __m128 ux = _mm_set1_ps(k.up[0]), uy = _mm_set1_ps(k.up[1]), uz = _mm_set1_ps(k.up[2]);
  const __m128 hx = _mm_set1_ps(k.h[0]), hy = _mm_set1_ps(k.h[1]), hz = _mm_set1_ps(k.h[2]);
  const __m128 hnx = _mm_set1_ps(k.hn[0]), hny = _mm_set1_ps(k.hn[1]), hnz = _mm_set1_ps(k.hn[2]);
  const __m128 narrow_cos2_h = _mm_set1_ps(k.narrow_cos2_h);
  const __m128 ahead_lowest = _mm_set1_ps(k.ahead_lowest_m);
  const __m128 cos2_h = _mm_set1_ps(f.cos2_h), tan2_v = _mm_set1_ps(f.tan2_v);
  const __m128 range_min2 = _mm_set1_ps(f.range_min2), range_max2 = _mm_set1_ps(f.range_max2);
  const __m128 ground = _mm_set1_ps(f.ground_floor_m);
  const __m128 neg_below = _mm_set1_ps(-k.floor_below_m);
  if (f.keep_all) {
    // FilterMode::kNone: every finite point is kept.
    for (; i + 4 <= n; i += 4) {
      __m128 sx;
      __m128 sy;
      __m128 sz;
      sse::load4(xyz + std::size_t{3} * i, sx, sy, sz);
      is_finite |= std::uint64_t{static_cast<std::uint32_t>(
                       _mm_movemask_ps(sse::finite_mask(_mm_add_ps(_mm_add_ps(sx, sy), sz))))}
                   << i;
    }
    out.keep = is_finite;  // no floor test in this mode: `low` stays empty
  }
  for (; i + 4 <= n; i += 4) {
    __m128 sx;
    __m128 sy;
    __m128 sz;
    sse::load4(xyz + std::size_t{3} * i, sx, sy, sz);
    const __m128 fin = sse::finite_mask(_mm_add_ps(_mm_add_ps(sx, sy), sz));
    is_finite |= std::uint64_t{static_cast<std::uint32_t>(_mm_movemask_ps(fin))} << i;
    const __m128 rx = _mm_sub_ps(sx, kx);
    const __m128 ry = _mm_sub_ps(sy, ky);
    const __m128 rz = _mm_sub_ps(sz, kz);
    const __m128 along = _mm_add_ps(_mm_add_ps(_mm_mul_ps(rx, hx), _mm_mul_ps(ry, hy)), _mm_mul_ps(rz, hz));
    const __m128 in_front = _mm_cmpgt_ps(along, _mm_setzero_ps());
    // The cone only looks ahead, and a column of a spinning LiDAR is one azimuth: half of the
    // scan's columns fail this first test as a whole (a branch that is almost always predicted),
    // and their points are rejected without the remaining tests. The verdict is the same.
    if (_mm_movemask_ps(in_front) == 0) {
      continue;
    }
    const __m128 r2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(rx, rx), _mm_mul_ps(ry, ry)), _mm_mul_ps(rz, rz));
    const __m128 up = _mm_add_ps(_mm_add_ps(_mm_mul_ps(rx, ux), _mm_mul_ps(ry, uy)), _mm_mul_ps(rz, uz));
    const __m128 rxy2 = _mm_sub_ps(r2, _mm_mul_ps(up, up));
    __m128 in_cone = _mm_and_ps(in_front, _mm_cmpge_ps(_mm_mul_ps(along, along), _mm_mul_ps(cos2_h, rxy2)));
    // Likewise the columns in front but outside the horizontal field of view.
    if (_mm_movemask_ps(in_cone) == 0) {
      continue;
    }
    in_cone = _mm_and_ps(in_cone, _mm_cmple_ps(_mm_mul_ps(up, up), _mm_mul_ps(tan2_v, rxy2)));
    in_cone = _mm_and_ps(in_cone, _mm_cmpge_ps(r2, range_min2));
    in_cone = _mm_and_ps(in_cone, _mm_cmple_ps(r2, range_max2));
    in_cone = _mm_and_ps(in_cone, _mm_cmpge_ps(up, ground));
    // Outside the camera's own cone (the cone widened ahead) only what is not far below: a face
    // ahead, not the crest and berm of the bench below.
    const __m128 along_n = _mm_add_ps(_mm_add_ps(_mm_mul_ps(rx, hnx), _mm_mul_ps(ry, hny)), _mm_mul_ps(rz, hnz));
    const __m128 in_view = _mm_and_ps(_mm_cmpgt_ps(along_n, _mm_setzero_ps()),
                                      _mm_cmpge_ps(_mm_mul_ps(along_n, along_n), _mm_mul_ps(narrow_cos2_h, rxy2)));
    in_cone = _mm_and_ps(in_cone, _mm_or_ps(in_view, _mm_cmpge_ps(up, ahead_lowest)));
    const __m128 kept = _mm_and_ps(fin, in_cone);
    // is_floor's height is Eigen's dot, r_x u_x + (r_y u_y + r_z u_z): the same products, summed
    // in that order, give the same float and so the same verdict.
    const __m128 height = _mm_add_ps(_mm_mul_ps(rx, ux), _mm_add_ps(_mm_mul_ps(ry, uy), _mm_mul_ps(rz, uz)));
    const __m128 low = _mm_and_ps(kept, _mm_cmplt_ps(height, neg_below));
    out.keep |= std::uint64_t{static_cast<std::uint32_t>(_mm_movemask_ps(kept))} << i;
    out.low |= std::uint64_t{static_cast<std::uint32_t>(_mm_movemask_ps(low))} << i;
  }
#endif
  for (; i < n; ++i) {
    bool point_finite = false;
    const float* p = xyz + std::size_t{3} * i;
    const std::uint64_t kept = keep_point(p[0], p[1], p[2], k, point_finite) ? 1U : 0U;
    out.keep |= kept << i;
    out.low |= kept << i;  // is_floor tests the height itself
    is_finite |= std::uint64_t{point_finite} << i;
  }
  finite += count_bits(is_finite);
  return out;
}

// Writes the `n` points of a block that keeps something to `out` (packed xyz): the kept points
// (bits of `keep`) in map, NaN elsewhere, so the surface set stays an organised scan. Returns the
// points written; overflowed points are dropped and added to `overflowed` (see write_point).
// Branch-free, four points per step with SSE2, the rest with write_point. O(n).
std::uint32_t write_block(const float* xyz, std::uint32_t n, std::uint64_t keep, const Eigen::Matrix3f& R,
                          const Eigen::Vector3f& t, float* out, std::uint32_t& overflowed) {
  std::uint64_t written_bits = 0;
  std::uint32_t i = 0;
#if defined(__SSE2__)
  __m128 r[3][3];
  __m128 tv[3];
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      r[row][col] = _mm_set1_ps(R(row, col));
    }
    tv[row] = _mm_set1_ps(t(row));
  }
  const __m128i lane_bits = _mm_setr_epi32(1, 2, 4, 8);
  const __m128 nan = _mm_castsi128_ps(_mm_set1_epi32(static_cast<int>(kNanBits)));
  for (; i + 4 <= n; i += 4) {
    __m128 s[3];
    sse::load4(xyz + std::size_t{3} * i, s[0], s[1], s[2]);
    __m128 p[3];
    for (int row = 0; row < 3; ++row) {
      p[row] = _mm_add_ps(
          _mm_add_ps(_mm_mul_ps(r[row][0], s[0]), _mm_add_ps(_mm_mul_ps(r[row][1], s[1]), _mm_mul_ps(r[row][2], s[2]))),
          tv[row]);
    }
    const __m128 fin = _mm_and_ps(_mm_and_ps(sse::finite_mask(p[0]), sse::finite_mask(p[1])), sse::finite_mask(p[2]));
    const auto bits = static_cast<std::int32_t>((keep >> i) & 0xFU);
    const __m128 kept = _mm_castsi128_ps(_mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(bits), lane_bits), lane_bits));
    const __m128 write = _mm_and_ps(kept, fin);
    written_bits |= std::uint64_t{static_cast<std::uint32_t>(_mm_movemask_ps(write))} << i;
    for (__m128& v : p) {
      v = _mm_or_ps(_mm_and_ps(write, v), _mm_andnot_ps(write, nan));
    }
    sse::store4(out + std::size_t{3} * i, p[0], p[1], p[2]);
  }
#endif
  for (; i < n; ++i) {
    written_bits |=
        std::uint64_t{write_point(xyz + std::size_t{3} * i, ((keep >> i) & 1U) != 0U, R, t, out + std::size_t{3} * i)}
        << i;
  }
  // Kept but not written: overflowed in map.
  overflowed += count_bits(keep & ~written_bits);
  return count_bits(written_bits);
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
  size_ = rings_ = columns_ = surface_columns_ = finite_ = kept_ = non_finite_ = 0;
  near_floor_top_z_m_ = std::numeric_limits<float>::quiet_NaN();
  view_floor_top_z_m_ = std::numeric_limits<float>::quiet_NaN();
  return true;
}

bool ScanProcessor::process(std::span<const Eigen::Vector3f> points_sensor, std::uint32_t rings, std::uint32_t columns,
                            const Transform& T_map_sensor, const ViewPose& vehicle, const ViewParams& view,
                            const FilterParams& filter, int travel_side) {
  const std::uint64_t n = static_cast<std::uint64_t>(rings) * columns;
  const bool pose_finite = T_map_sensor.matrix().allFinite() && vehicle.p_map_m.allFinite() &&
                           std::isfinite(vehicle.yaw_rad) && std::isfinite(view.camera_yaw_rad);
  if (capacity_ == 0 || n == 0 || n > capacity_ || points_sensor.size() != n || !pose_finite) {
    size_ = rings_ = columns_ = surface_columns_ = finite_ = kept_ = floor_ = 0;
    near_floor_top_z_m_ = std::numeric_limits<float>::quiet_NaN();
    view_floor_top_z_m_ = std::numeric_limits<float>::quiet_NaN();
    ++refused_;
    return false;
  }
  rings_ = rings;
  columns_ = columns;
  // The filter reads the scan in blocks of one column's rings: it has no branch, so the compiler
  // vectorises it, and it only marks points. Columns that keep nothing (most of a spinning
  // LiDAR's, outside the view cone) are never transformed or written.
  const Eigen::Matrix3f R = T_map_sensor.linear().cast<float>();
  const Eigen::Vector3f t = T_map_sensor.translation().cast<float>();
  const double heading = vehicle.yaw_rad + view.camera_yaw_rad;
  BlockConstants k;
  k.f = SurfaceFilter::from(filter, view);
  // The cone widened on the travel side is a symmetric cone about a turned heading.
  const double half_h = view.hfov_rad / 2.0 + filter.margin_rad;
  const double ahead =
      travel_side != 0 && filter.mode == FilterMode::kCone ? std::max(half_h, filter.ahead_rad) : half_h;
  const double turn = 0.5 * (ahead - half_h) * (travel_side > 0 ? 1.0 : -1.0);
  const double wide_half = 0.5 * (ahead + half_h);
  k.narrow_cos2_h = k.f.cos2_h;
  k.ahead_lowest_m =
      ahead > half_h ? static_cast<float>(-filter.floor_min_below_m) : -std::numeric_limits<float>::infinity();
  k.f.cos2_h = static_cast<float>(std::cos(wide_half) * std::cos(wide_half));
  const Eigen::Vector3f h_map(static_cast<float>(std::cos(heading + turn)),
                              static_cast<float>(std::sin(heading + turn)), 0.0F);
  const Eigen::Vector3f hn_map(static_cast<float>(std::cos(heading)), static_cast<float>(std::sin(heading)), 0.0F);
  const Eigen::Vector3f x_sensor = R.transpose() * (vehicle.p_map_m.cast<float>() - t);
  const Eigen::Vector3f h_sensor = R.transpose() * h_map;
  const Eigen::Vector3f hn_sensor = R.transpose() * hn_map;
  const Eigen::Vector3f up_sensor = R.transpose() * Eigen::Vector3f::UnitZ();
  for (int i = 0; i < 3; ++i) {
    k.x[i] = x_sensor(i);
    k.h[i] = h_sensor(i);
    k.hn[i] = hn_sensor(i);
    k.up[i] = up_sensor(i);
  }

  FloorTest floor;
  floor.on = filter.mode == FilterMode::kCone && filter.floor_slope_max_rad > 0.0;
  floor.tan2_slope = static_cast<float>(std::tan(filter.floor_slope_max_rad) * std::tan(filter.floor_slope_max_rad));
  floor.below_m = static_cast<float>(filter.floor_min_below_m);
  floor.stride = std::max(1U, rings / kRingsPerStride);
  floor.x = x_sensor;
  floor.up = up_sensor;
  k.floor_below_m = floor.below_m;
  std::uint32_t floor_points = 0;
  // A floor only spoils the image when it is nearer than the face by more than the VD tolerance:
  // the berm right behind a bench crest the vehicle holds d_view to lies at about d_view too, and
  // counting it (the pit's berm at z = 12 m) lifted every sweep above the crest to 20 m.
  const double near_floor_m = std::max(0.0, view.d_view_m - kNearFloorMargin_m);
  const auto near_floor_r2 = static_cast<float>(near_floor_m * near_floor_m);
  const double view_floor_m = view.d_view_m + kNearFloorMargin_m;
  const auto view_floor_r2 = static_cast<float>(view_floor_m * view_floor_m);
  float near_floor_top_z = -std::numeric_limits<float>::infinity();
  float view_floor_top_z = -std::numeric_limits<float>::infinity();

  std::uint32_t finite = 0;
  std::uint32_t kept = 0;
  std::uint32_t out_columns = 0;
  std::uint32_t overflowed = 0;
  const Eigen::Vector3f* in = points_sensor.data();
  for (std::uint32_t c = 0; c < columns; ++c) {
    const Eigen::Vector3f* src = in + std::size_t{c} * rings;
    Eigen::Vector3f* dst = surface_.get() + std::size_t{out_columns} * rings;
    std::uint32_t column_kept = 0;
    for (std::uint32_t r0 = 0; r0 < rings; r0 += kBlockSize) {
      const std::uint32_t m = std::min(kBlockSize, rings - r0);
      const BlockMasks masks = filter_block(src[r0].data(), m, k, finite);
      std::uint64_t keep = masks.keep;
      if (keep == 0 && column_kept == 0) {
        continue;  // nothing of this column so far: no need to write (the slot may be reused)
      }
      if (column_kept == 0 && r0 > 0) {
        // The first kept block of a column that skipped earlier blocks: those rows are NaN.
        for (std::uint32_t i = 0; i < r0; ++i) {
          dst[i] = Eigen::Vector3f::Constant(std::bit_cast<float>(kNanBits));
        }
      }
      if (floor.on) {
        // Only the kept points low enough to be floor, one set bit at a time.
        for (std::uint64_t todo = masks.low; todo != 0; todo &= todo - 1) {
          const auto i = static_cast<std::uint32_t>(std::countr_zero(todo));
          if (is_floor(src, rings, r0 + i, floor)) {
            keep &= ~(std::uint64_t{1} << i);
            ++floor_points;
            // Inside the camera's own cone: the cone widened ahead keeps nothing this low.
            const float r2 = (src[r0 + i] - x_sensor).squaredNorm();
            if (r2 < view_floor_r2) {
              const float z = (R * src[r0 + i] + t).z();
              view_floor_top_z = std::max(view_floor_top_z, z);
              if (r2 < near_floor_r2) {
                near_floor_top_z = std::max(near_floor_top_z, z);
              }
            }
          }
        }
      }
      column_kept += write_block(src[r0].data(), m, keep, R, t, dst[r0].data(), overflowed);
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
  view_floor_top_z_m_ = std::isfinite(view_floor_top_z) ? view_floor_top_z : std::numeric_limits<float>::quiet_NaN();
  non_finite_ += overflowed;
  return true;
}

}  // namespace saflip::core
