#pragma once
// The simulated world's ground truth (DESIGN 7): one triangle mesh in an Embree 3 scene.
// It answers ray casts (the LiDAR's and the camera's) and nearest-surface-point queries
// (viewing distance, clearance).
//
// Thread context: create() and the destructor on one thread; after create() every query is
// const and may run on many threads at once (Embree's committed scenes are read-only).

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>

#include "saflip/sim/world/mesh.hpp"

namespace saflip::sim {

struct Ray {
  Eigen::Vector3f origin_m = Eigen::Vector3f::Zero();
  Eigen::Vector3f direction = Eigen::Vector3f::UnitX();  // need not be unit; distances are in its units
  float t_min = 0.0F;
  float t_max = std::numeric_limits<float>::infinity();
};

struct RayHit {
  float distance = std::numeric_limits<float>::infinity();  // ray parameter t; inf when missed
  std::uint32_t triangle = std::numeric_limits<std::uint32_t>::max();
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();  // unit geometric normal of the mesh winding

  [[nodiscard]] bool hit() const { return distance < std::numeric_limits<float>::infinity(); }
};

struct SurfacePoint {
  Eigen::Vector3d p_map_m = Eigen::Vector3d::Zero();
  double distance_m = std::numeric_limits<double>::infinity();
  std::uint32_t triangle = std::numeric_limits<std::uint32_t>::max();
};

class World {
 public:
  /// Builds the Embree scene over `mesh` (which World keeps). Returns null and a message when
  /// the mesh is invalid or Embree fails. Allocates; O(triangles log triangles).
  static std::unique_ptr<World> create(TriangleMesh mesh, std::string& error);

  World(const World&) = delete;
  World& operator=(const World&) = delete;
  ~World();

  /// First hit along one ray in (t_min, t_max]. No allocation; O(log triangles) typical.
  [[nodiscard]] RayHit cast(const Ray& ray) const;

  /// A batch of rays (e.g. a LiDAR scan's 65,536) in one call: hits[i] answers rays[i].
  /// Returns false, touching nothing, when the spans differ in size. No allocation: rays go to
  /// Embree in SIMD packets of 16 consecutive rays (order rays so neighbours are coherent, as a
  /// scan's are). O(rays log triangles).
  bool cast_batch(std::span<const Ray> rays, std::span<RayHit> hits) const;

  /// cast_batch split over `threads` threads (the caller's plus threads - 1 started for the
  /// call) when the batch has at least 4,096 rays: the same hits, sooner on a multi-core host.
  /// Allocates the threads' stacks (host-side simulation only); with threads <= 1 it is
  /// cast_batch.
  bool cast_batch_parallel(std::span<const Ray> rays, std::span<RayHit> hits, unsigned threads) const;

  /// True when anything blocks the segment from `from` to `to` (shortened by `margin_m` at the
  /// far end, so a surface point does not block itself). No allocation.
  [[nodiscard]] bool occluded(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double margin_m = 0.05) const;

  /// Nearest surface point to `p` within `max_distance_m` (exact, closest point over all
  /// triangles). Returns false when no surface is that close. No allocation; O(log triangles)
  /// typical.
  bool nearest(const Eigen::Vector3d& p_map_m, double max_distance_m, SurfacePoint& out) const;

  [[nodiscard]] const TriangleMesh& mesh() const { return mesh_; }

 private:
  World() = default;
  struct Impl;
  TriangleMesh mesh_;
  std::unique_ptr<Impl> impl_;
};

/// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
/// No allocation, O(1). Exposed for its test.
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c);

}  // namespace saflip::sim
