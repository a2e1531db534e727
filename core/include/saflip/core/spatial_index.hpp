#pragma once
// Exact nearest-neighbour search over one organised LiDAR scan, rebuilt every scan (DESIGN 4.6).
//
// The scan is a rings x columns image stored column-major: point (ring r, column c) is at
// index c * rings + r, the order in which spinning LiDARs deliver their firings. The index
// cuts the image into tiles (4 rings x 16 columns by default), takes each tile's axis-aligned
// box in one streaming pass, and stacks the boxes into an implicit binary tree (column blocks
// split first, then ring blocks). Queries walk the tree nearer child first and prune on box
// distance, so the answer is exact: the same squared distance a brute-force scan computes in the
// same float arithmetic.
//
// Why not a KD-tree: the planner asks 2N..4N questions per scan, so build cost dominates; a
// split-based build costs milliseconds and (nanoflann) allocates on every build. See
// ../shared/notes/spatial-index.md.
//
// An unorganised cloud can be indexed as 1 x N; the answers stay exact, pruning is only as good
// as the spatial coherence of consecutive points (sort them first where time allows).

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>

namespace saflip::core {

/// One neighbour: the point's storage index in the scan and its squared distance.
struct Neighbour {
  std::uint32_t index = std::numeric_limits<std::uint32_t>::max();
  float distance_sq_m2 = std::numeric_limits<float>::infinity();
};

/// Axis-aligned box. An empty box has min = +inf and max = -inf, so every distance to it is +inf.
struct Box3f {
  float min[3];
  float max[3];
};

class OrganisedIndex {
 public:
  static constexpr std::uint32_t kTileArea = 64;  // points per leaf tile

  OrganisedIndex() = default;
  OrganisedIndex(const OrganisedIndex&) = delete;
  OrganisedIndex& operator=(const OrganisedIndex&) = delete;
  OrganisedIndex(OrganisedIndex&&) noexcept = default;
  OrganisedIndex& operator=(OrganisedIndex&&) noexcept = default;
  ~OrganisedIndex() = default;

  /// Sizes every buffer for scans of at most `max_points` points and at most `max_rings` rings.
  /// Allocates: call once at start-up. Returns false (and leaves the index unusable) when a
  /// size is zero. O(max_rings) plus the allocation.
  bool init(std::uint32_t max_points, std::uint32_t max_rings);

  /// Rebuilds over `points` (rings x columns, column-major). The index keeps a view of the
  /// points: they must stay unchanged until the next rebuild. Non-finite points are excluded and
  /// counted. Returns false, leaving an empty index, when the layout does not fit the capacity
  /// set by init or points.size() != rings * columns.
  /// No allocation. O(points) time, one streaming pass. Not thread-safe against queries.
  bool rebuild(std::span<const Eigen::Vector3f> points, std::uint32_t rings, std::uint32_t columns);

  /// Nearest point to `query`. Returns false (out untouched) when the index holds no finite
  /// point. No allocation; O(log tiles + visited tiles x 64). Const: queries may run on one
  /// thread concurrently with each other, never with rebuild.
  bool nearest(const Eigen::Vector3f& query, Neighbour& out) const;

  /// True when some point lies within `radius_m` of `query` (distance <= radius; a negative or
  /// non-finite radius finds nothing). Stops at the
  /// first such point. No allocation.
  [[nodiscard]] bool any_within(const Eigen::Vector3f& query, float radius_m) const;

  /// Points indexed by the last successful rebuild (finite ones only).
  [[nodiscard]] std::uint32_t size() const { return finite_points_; }
  [[nodiscard]] bool empty() const { return finite_points_ == 0; }
  /// Non-finite points rejected by the last rebuild.
  [[nodiscard]] std::uint32_t rejected_points() const { return rejected_points_; }
  /// Rebuilds refused because the layout did not fit, since init.
  [[nodiscard]] std::uint32_t refused_rebuilds() const { return refused_rebuilds_; }
  [[nodiscard]] std::uint32_t capacity_points() const { return max_points_; }

 private:
  struct Layout {
    std::uint32_t rings = 0, columns = 0;
    std::uint32_t tile_rings = 0, tile_columns = 0;  // shape of one leaf tile
    std::uint32_t tiles_r = 0, tiles_c = 0;          // tiles along rings and columns
    std::uint32_t leaves_r = 0, leaves_c = 0;        // padded to powers of two
  };
  static Layout make_layout(std::uint32_t rings, std::uint32_t columns);
  static std::uint32_t build_leaves_generic(const Eigen::Vector3f* p, const Layout& l, Box3f* leaf_boxes);
  static std::uint32_t build_leaves_four_rings(const Eigen::Vector3f* p, const Layout& l, Box3f* leaf_boxes);
  void clear();
  void scan_leaf(std::uint32_t leaf, const Eigen::Vector3f& q, Neighbour& best) const;
  [[nodiscard]] bool leaf_any_within(std::uint32_t leaf, const Eigen::Vector3f& q, float r2) const;

  std::unique_ptr<Box3f[]> nodes_;  // implicit heap: root 1, children 2i and 2i+1
  std::uint32_t node_capacity_ = 0;
  std::uint32_t leaf_count_ = 0;  // padded, power of two
  std::uint32_t max_points_ = 0, max_rings_ = 0;
  Layout layout_{};
  const Eigen::Vector3f* points_ = nullptr;
  std::uint32_t finite_points_ = 0;
  std::uint32_t rejected_points_ = 0;
  std::uint32_t refused_rebuilds_ = 0;
};

/// Brute force over every point; the reference the index is tested against and the benchmark
/// baseline. Same contract as OrganisedIndex::nearest. No allocation, O(points).
bool brute_force_nearest(std::span<const Eigen::Vector3f> points, const Eigen::Vector3f& query, Neighbour& out);
/// Brute-force counterpart of OrganisedIndex::any_within.
bool brute_force_any_within(std::span<const Eigen::Vector3f> points, const Eigen::Vector3f& query, float radius_m);

/// Squared distance in the exact float expression every saflip search uses, so that results
/// compare bit for bit.
inline float distance_sq(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float dx = a.x() - b.x();
  const float dy = a.y() - b.y();
  const float dz = a.z() - b.z();
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace saflip::core
