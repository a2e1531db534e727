#include <algorithm>
#include <bit>
#include <cmath>

#include "packed_xyz_sse.hpp"
#include "saflip/core/spatial_index.hpp"

namespace saflip::core {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::uint32_t kPreferredTileRings = 4;
constexpr std::uint32_t kMaxDepth = 40;  // > log2 of any leaf count a uint32 allows

constexpr Box3f empty_box() {
  return Box3f{{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}};
}

std::uint32_t ceil_div(std::uint32_t a, std::uint32_t b) {
  return (a + b - 1) / b;
}

// Squared distance from q to the box; +inf for an empty box. Each term rounds monotonically, so
// it never exceeds the float distance to any point inside the box: pruning on it is exact.
inline float box_distance_sq(const Box3f& b, const Eigen::Vector3f& q) {
  float d2 = 0.0F;
  for (int k = 0; k < 3; ++k) {
    const float lo = b.min[k] - q[k];
    const float hi = q[k] - b.max[k];
    const float d = std::max(0.0F, std::max(lo, hi));
    d2 += d * d;
  }
  return d2;
}

inline void grow(Box3f& b, const Eigen::Vector3f& p) {
  for (int k = 0; k < 3; ++k) {
    b.min[k] = std::min(b.min[k], p[k]);
    b.max[k] = std::max(b.max[k], p[k]);
  }
}

inline Box3f unite(const Box3f& a, const Box3f& b) {
  Box3f u{};
  for (int k = 0; k < 3; ++k) {
    u.min[k] = std::min(a.min[k], b.min[k]);
    u.max[k] = std::max(a.max[k], b.max[k]);
  }
  return u;
}

// Streaming pass for tiles of any shape: one point at a time. Returns the non-finite count.
std::uint32_t leaves_generic(const Eigen::Vector3f* p, std::uint32_t rings, std::uint32_t columns,
                             std::uint32_t tile_rings, std::uint32_t tile_columns, std::uint32_t leaves_r,
                             Box3f* leaf_boxes) {
  std::uint32_t rejected = 0;
  for (std::uint32_t c = 0; c < columns; ++c) {
    Box3f* block = leaf_boxes + std::size_t{c / tile_columns} * leaves_r;
    for (std::uint32_t r = 0; r < rings; ++r, ++p) {
      if (!p->allFinite()) {
        ++rejected;
        continue;
      }
      grow(block[r / tile_rings], *p);
    }
  }
  return rejected;
}

// Four consecutive points of one column are 12 consecutive floats whose lanes always hold the
// same components (x y z x | y z x y | z x y z). A ring tile's box is therefore a 12-wide running
// min/max over the tile's columns, reduced to 3 components once per tile.
#if defined(__SSE2__)
// Points of the 4-ring x `columns` tile starting at `f` with a non-finite coordinate, counted
// exactly: one bit per lane, then per point.
inline std::uint32_t quad_tile_bad_points(const float* f, std::size_t stride, std::uint32_t columns) {
  std::uint32_t bad_points = 0;
  for (std::uint32_t c = 0; c < columns; ++c, f += stride) {
    unsigned bad = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const __m128 v = _mm_loadu_ps(f + 4 * k);
      bad |= static_cast<unsigned>(_mm_movemask_ps(sse::finite_mask(v)) ^ 0xF) << (4U * static_cast<unsigned>(k));
    }
    // One bit per point (bits 0, 3, 6, 9) set when any of its three lanes is bad; then their sum.
    const unsigned per_point = (bad | (bad >> 1) | (bad >> 2)) & 0x249U;
    bad_points += (per_point + (per_point >> 3) + (per_point >> 6) + (per_point >> 9)) & 0x7U;
  }
  return bad_points;
}

// Box of the 4-ring x `columns` tile starting at `f` (column stride `stride` floats). Returns the
// number of points with a non-finite coordinate; those (NaN) never enter the box.
inline std::uint32_t quad_tile_box(const float* f, std::size_t stride, std::uint32_t columns, Box3f& box) {
  __m128 mn[3] = {_mm_set1_ps(kInf), _mm_set1_ps(kInf), _mm_set1_ps(kInf)};
  __m128 mx[3] = {_mm_set1_ps(-kInf), _mm_set1_ps(-kInf), _mm_set1_ps(-kInf)};
  // Lanes that were non-finite in some column, and in every column: a tile of a scan is nearly
  // always wholly finite (the face) or wholly without returns (sky), and then these two give the
  // count; only a mixed tile is counted point by point, in a second pass over it (in L1).
  __m128 any_bad = _mm_setzero_ps();
  __m128 all_bad = _mm_castsi128_ps(_mm_set1_epi32(-1));
  const float* col = f;
  for (std::uint32_t c = 0; c < columns; ++c, col += stride) {
    for (std::size_t k = 0; k < 3; ++k) {
      const __m128 v = _mm_loadu_ps(col + 4 * k);
      // MINPS/MAXPS return their second operand when either is NaN: the accumulator survives.
      mn[k] = _mm_min_ps(v, mn[k]);
      mx[k] = _mm_max_ps(v, mx[k]);
      const __m128 d = _mm_sub_ps(v, v);  // 0 when finite, NaN for NaN and +-inf
      const __m128 bad = _mm_cmpunord_ps(d, d);
      any_bad = _mm_or_ps(any_bad, bad);
      all_bad = _mm_and_ps(all_bad, bad);
    }
  }
  std::uint32_t bad_points = 0;
  if (_mm_movemask_ps(any_bad) != 0) {
    bad_points = _mm_movemask_ps(all_bad) == 0xF ? 4 * columns : quad_tile_bad_points(f, stride, columns);
  }
  alignas(16) float lo[12];
  alignas(16) float hi[12];
  for (std::size_t k = 0; k < 3; ++k) {
    _mm_store_ps(lo + 4 * k, mn[k]);
    _mm_store_ps(hi + 4 * k, mx[k]);
  }
  for (int axis = 0; axis < 3; ++axis) {
    for (int lane = axis; lane < 12; lane += 3) {
      box.min[axis] = std::min(box.min[axis], lo[lane]);
      box.max[axis] = std::max(box.max[axis], hi[lane]);
    }
  }
  return bad_points;
}
#else
inline std::uint32_t quad_tile_box(const float* f, std::size_t stride, std::uint32_t columns, Box3f& box) {
  float lo[12];
  float hi[12];
  for (int k = 0; k < 12; ++k) {
    lo[k] = kInf;
    hi[k] = -kInf;
  }
  std::uint32_t bad_points = 0;
  for (std::uint32_t c = 0; c < columns; ++c, f += stride) {
    for (int k = 0; k < 12; ++k) {
      lo[k] = f[k] < lo[k] ? f[k] : lo[k];  // keeps lo when f[k] is NaN
      hi[k] = f[k] > hi[k] ? f[k] : hi[k];
    }
    for (int i = 0; i < 4; ++i) {
      const float s = f[3 * i] + f[3 * i + 1] + f[3 * i + 2];
      bad_points += (s - s == 0.0F) ? 0U : 1U;
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    for (int lane = axis; lane < 12; lane += 3) {
      box.min[axis] = std::min(box.min[axis], lo[lane]);
      box.max[axis] = std::max(box.max[axis], hi[lane]);
    }
  }
  return bad_points;
}
#endif

struct StackEntry {
  std::uint32_t node;
  float distance_sq;
};

}  // namespace

OrganisedIndex::Layout OrganisedIndex::make_layout(std::uint32_t rings, std::uint32_t columns) {
  Layout l;
  l.rings = rings;
  l.columns = columns;
  l.tile_rings = std::min(kPreferredTileRings, rings);
  l.tile_columns = kTileArea / l.tile_rings;
  l.tiles_r = ceil_div(rings, l.tile_rings);
  l.tiles_c = ceil_div(columns, l.tile_columns);
  l.leaves_r = std::bit_ceil(l.tiles_r);
  l.leaves_c = std::bit_ceil(l.tiles_c);
  return l;
}

std::uint32_t OrganisedIndex::build_leaves_generic(const Eigen::Vector3f* p, const Layout& l, Box3f* leaf_boxes) {
  return leaves_generic(p, l.rings, l.columns, l.tile_rings, l.tile_columns, l.leaves_r, leaf_boxes);
}

std::uint32_t OrganisedIndex::build_leaves_four_rings(const Eigen::Vector3f* p, const Layout& l, Box3f* leaf_boxes) {
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points must be packed xyz floats");
  const std::uint32_t full_tiles_r = l.rings / kPreferredTileRings;
  const std::uint32_t tail_rings = l.rings - full_tiles_r * kPreferredTileRings;
  const std::size_t stride = std::size_t{3} * l.rings;
  const float* f = p->data();
  std::uint32_t rejected = 0;
  // A column block (tile_columns columns x all rings) is a few KB: it stays in L1 while its ring
  // tiles are reduced one after another with their accumulators in registers.
  for (std::uint32_t c0 = 0; c0 < l.columns; c0 += l.tile_columns) {
    const std::uint32_t width = std::min(l.tile_columns, l.columns - c0);
    Box3f* block = leaf_boxes + std::size_t{c0 / l.tile_columns} * l.leaves_r;
    const float* block_f = f + stride * c0;
    for (std::uint32_t t = 0; t < full_tiles_r; ++t) {
      rejected += quad_tile_box(block_f + std::size_t{12} * t, stride, width, block[t]);
    }
    // Ragged last ring tile (rings not a multiple of four): point by point.
    for (std::uint32_t c = c0; c < c0 + width; ++c) {
      const Eigen::Vector3f* tail = p + std::size_t{c} * l.rings + std::size_t{full_tiles_r} * kPreferredTileRings;
      for (std::uint32_t r = 0; r < tail_rings; ++r) {
        if (!tail[r].allFinite()) {
          ++rejected;
          continue;
        }
        grow(block[full_tiles_r], tail[r]);
      }
    }
  }
  return rejected;
}

bool OrganisedIndex::init(std::uint32_t max_points, std::uint32_t max_rings) {
  clear();
  nodes_.reset();
  node_capacity_ = 0;
  max_points_ = 0;
  max_rings_ = 0;
  if (max_points == 0 || max_rings == 0) {
    return false;
  }
  // The padded leaf count depends on the layout; take the worst layout any scan of at most
  // max_points points and max_rings rings can have. The leaf count grows with the column count,
  // so for each ring count the widest scan is the worst.
  std::uint64_t worst_leaves = 1;
  const std::uint32_t ring_limit = std::min(max_rings, max_points);
  for (std::uint32_t r = 1; r <= ring_limit; ++r) {
    const Layout l = make_layout(r, max_points / r);
    worst_leaves = std::max<std::uint64_t>(worst_leaves, std::uint64_t{l.leaves_r} * l.leaves_c);
  }
  node_capacity_ = static_cast<std::uint32_t>(2 * worst_leaves);
  nodes_ = std::make_unique<Box3f[]>(node_capacity_);
  max_points_ = max_points;
  max_rings_ = max_rings;
  return true;
}

void OrganisedIndex::clear() {
  points_ = nullptr;
  leaf_count_ = 0;
  finite_points_ = 0;
  rejected_points_ = 0;
  layout_ = Layout{};
}

bool OrganisedIndex::rebuild(std::span<const Eigen::Vector3f> points, std::uint32_t rings, std::uint32_t columns) {
  clear();
  const std::uint64_t n = std::uint64_t{rings} * columns;
  if (!nodes_ || n != points.size() || n > max_points_ || rings > max_rings_) {
    ++refused_rebuilds_;
    return false;
  }
  if (n == 0) {
    return true;  // a valid, empty scan
  }
  const Layout l = make_layout(rings, columns);
  const std::uint32_t leaves = l.leaves_r * l.leaves_c;
  if (2 * std::uint64_t{leaves} > node_capacity_) {
    ++refused_rebuilds_;
    return false;
  }
  Box3f* leaf_boxes = nodes_.get() + leaves;
  std::fill(leaf_boxes, leaf_boxes + leaves, empty_box());

  const std::uint32_t rejected = l.tile_rings == kPreferredTileRings
                                     ? build_leaves_four_rings(points.data(), l, leaf_boxes)
                                     : build_leaves_generic(points.data(), l, leaf_boxes);
  for (std::size_t i = leaves - 1; i >= 1; --i) {
    nodes_[i] = unite(nodes_[2 * i], nodes_[2 * i + 1]);
  }
  layout_ = l;
  leaf_count_ = leaves;
  points_ = points.data();
  rejected_points_ = rejected;
  finite_points_ = static_cast<std::uint32_t>(n) - rejected;
  return true;
}

void OrganisedIndex::scan_leaf(std::uint32_t leaf, const Eigen::Vector3f& q, Neighbour& best) const {
  const std::uint32_t tc = leaf / layout_.leaves_r;
  const std::uint32_t tr = leaf % layout_.leaves_r;
  const std::uint32_t r0 = tr * layout_.tile_rings;
  const std::uint32_t r1 = std::min(r0 + layout_.tile_rings, layout_.rings);
  const std::uint32_t c0 = tc * layout_.tile_columns;
  const std::uint32_t c1 = std::min(c0 + layout_.tile_columns, layout_.columns);
#if defined(__SSE2__)
  if (r1 - r0 == kPreferredTileRings) {
    // A tile column is four consecutive points: their distances four at a time. Only a column
    // holding a point nearer than the best so far can change it, and the scalar loop then takes
    // its points in order, so the answer (ties included) is the one point-by-point search gives.
    const __m128 qx = _mm_set1_ps(q.x());
    const __m128 qy = _mm_set1_ps(q.y());
    const __m128 qz = _mm_set1_ps(q.z());
    for (std::uint32_t c = c0; c < c1; ++c) {
      const std::uint32_t base = c * layout_.rings + r0;
      const __m128 d2 = sse::distance_sq4(points_[base].data(), qx, qy, qz);
      if (_mm_movemask_ps(_mm_cmplt_ps(d2, _mm_set1_ps(best.distance_sq_m2))) == 0) {
        continue;  // NaN compares false, as below
      }
      alignas(16) float d[4];
      _mm_store_ps(d, d2);
      for (std::uint32_t r = 0; r < kPreferredTileRings; ++r) {
        if (d[r] < best.distance_sq_m2) {
          best.distance_sq_m2 = d[r];
          best.index = base + r;
        }
      }
    }
    return;
  }
#endif
  for (std::uint32_t c = c0; c < c1; ++c) {
    const std::uint32_t base = c * layout_.rings;
    for (std::uint32_t r = r0; r < r1; ++r) {
      // Non-finite points give NaN or +inf here, and neither is < best.
      const float d2 = distance_sq(points_[base + r], q);
      if (d2 < best.distance_sq_m2) {
        best.distance_sq_m2 = d2;
        best.index = base + r;
      }
    }
  }
}

bool OrganisedIndex::leaf_any_within(std::uint32_t leaf, const Eigen::Vector3f& q, float r2) const {
  const std::uint32_t tc = leaf / layout_.leaves_r;
  const std::uint32_t tr = leaf % layout_.leaves_r;
  const std::uint32_t r0 = tr * layout_.tile_rings;
  const std::uint32_t r1 = std::min(r0 + layout_.tile_rings, layout_.rings);
  const std::uint32_t c0 = tc * layout_.tile_columns;
  const std::uint32_t c1 = std::min(c0 + layout_.tile_columns, layout_.columns);
#if defined(__SSE2__)
  if (r1 - r0 == kPreferredTileRings) {
    const __m128 qx = _mm_set1_ps(q.x());
    const __m128 qy = _mm_set1_ps(q.y());
    const __m128 qz = _mm_set1_ps(q.z());
    const __m128 radius2 = _mm_set1_ps(r2);
    for (std::uint32_t c = c0; c < c1; ++c) {
      const std::uint32_t base = c * layout_.rings + r0;
      const __m128 d2 = sse::distance_sq4(points_[base].data(), qx, qy, qz);
      if (_mm_movemask_ps(_mm_cmple_ps(d2, radius2)) != 0) {
        return true;
      }
    }
    return false;
  }
#endif
  for (std::uint32_t c = c0; c < c1; ++c) {
    const std::uint32_t base = c * layout_.rings;
    for (std::uint32_t r = r0; r < r1; ++r) {
      if (distance_sq(points_[base + r], q) <= r2) {
        return true;
      }
    }
  }
  return false;
}

bool OrganisedIndex::nearest(const Eigen::Vector3f& query, Neighbour& out) const {
  if (finite_points_ == 0 || !query.allFinite()) {
    return false;
  }
  Neighbour best;
  StackEntry stack[kMaxDepth];
  std::uint32_t top = 0;
  stack[top++] = {1, box_distance_sq(nodes_[1], query)};
  while (top > 0) {
    const StackEntry e = stack[--top];
    if (e.distance_sq >= best.distance_sq_m2) {
      continue;
    }
    if (e.node >= leaf_count_) {
      scan_leaf(e.node - leaf_count_, query, best);
      continue;
    }
    const std::uint32_t a = 2 * e.node;
    const std::uint32_t b = a + 1;
    const float da = box_distance_sq(nodes_[a], query);
    const float db = box_distance_sq(nodes_[b], query);
    // Push the farther child first so the nearer one is searched first and tightens `best`.
    if (da <= db) {
      if (db < best.distance_sq_m2) {
        stack[top++] = {b, db};
      }
      if (da < best.distance_sq_m2) {
        stack[top++] = {a, da};
      }
    } else {
      if (da < best.distance_sq_m2) {
        stack[top++] = {a, da};
      }
      if (db < best.distance_sq_m2) {
        stack[top++] = {b, db};
      }
    }
  }
  if (best.index == std::numeric_limits<std::uint32_t>::max()) {
    return false;  // every finite point is too far to square in float
  }
  out = best;
  return true;
}

bool OrganisedIndex::any_within(const Eigen::Vector3f& query, float radius_m) const {
  if (finite_points_ == 0 || !query.allFinite() || !(radius_m >= 0.0F) || !std::isfinite(radius_m)) {
    return false;
  }
  const float r2 = radius_m * radius_m;
  std::uint32_t stack[kMaxDepth];
  std::uint32_t top = 0;
  stack[top++] = 1;
  while (top > 0) {
    const std::uint32_t node = stack[--top];
    if (box_distance_sq(nodes_[node], query) > r2) {
      continue;
    }
    if (node >= leaf_count_) {
      if (leaf_any_within(node - leaf_count_, query, r2)) {
        return true;
      }
      continue;
    }
    stack[top++] = 2 * node + 1;
    stack[top++] = 2 * node;
  }
  return false;
}

bool brute_force_nearest(std::span<const Eigen::Vector3f> points, const Eigen::Vector3f& query, Neighbour& out) {
  if (!query.allFinite()) {
    return false;
  }
  Neighbour best;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float d2 = distance_sq(points[i], query);
    if (d2 < best.distance_sq_m2) {
      best.distance_sq_m2 = d2;
      best.index = static_cast<std::uint32_t>(i);
    }
  }
  if (best.index == std::numeric_limits<std::uint32_t>::max()) {
    return false;
  }
  out = best;
  return true;
}

bool brute_force_any_within(std::span<const Eigen::Vector3f> points, const Eigen::Vector3f& query, float radius_m) {
  if (!query.allFinite() || !(radius_m >= 0.0F) || !std::isfinite(radius_m)) {
    return false;
  }
  const float r2 = radius_m * radius_m;
  return std::any_of(points.begin(), points.end(),
                     [&](const Eigen::Vector3f& p) { return distance_sq(p, query) <= r2; });
}

}  // namespace saflip::core
