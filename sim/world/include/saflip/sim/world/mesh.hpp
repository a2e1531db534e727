#pragma once
// Triangle meshes of the simulated world (DESIGN 7): the procedural pit wall, the simple ctest
// scenes and site models loaded from files all end up as one TriangleMesh, which World ray-casts.
//
// Winding convention: triangles are counter-clockwise seen from the open air, so the right-hand
// normal (b - a) x (c - a) points out of the rock, toward where the vehicle flies.
//
// Host code (sim): these functions allocate; none is on a real-time path. Any thread, no sharing.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace saflip::sim {

/// What a triangle is, so scoring can ask for "face" surface only (coverage of a region of
/// interest) without guessing from normals. Meshes loaded from files are all kUnknown.
enum class SurfaceKind : std::uint8_t { kUnknown = 0, kFace = 1, kBerm = 2, kGround = 3, kRoof = 4 };

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices_m;              // in map (ENU), metres
  std::vector<std::array<std::uint32_t, 3>> triangles;  // indices into vertices_m
  std::vector<SurfaceKind> kinds;                       // one per triangle

  [[nodiscard]] std::size_t triangle_count() const { return triangles.size(); }

  /// Appends a vertex; returns its index. O(1) amortised.
  std::uint32_t add_vertex(const Eigen::Vector3f& p_m);
  /// Appends triangle (a, b, c) counter-clockwise seen from the open air. O(1) amortised.
  void add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, SurfaceKind kind);
  /// Appends the quad a-b-c-d (counter-clockwise seen from the air) as two triangles.
  void add_quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c, const Eigen::Vector3f& d,
                SurfaceKind kind);
  /// Appends another mesh (its indices shifted). O(other).
  void append(const TriangleMesh& other);

  /// Unit normal of triangle i (right-hand rule); zero for a degenerate triangle. O(1).
  [[nodiscard]] Eigen::Vector3d normal(std::size_t i) const;
  /// Area of triangle i in m^2. O(1).
  [[nodiscard]] double area(std::size_t i) const;
  /// Axis-aligned bounds of all vertices; min > max when empty. O(vertices).
  void bounds(Eigen::Vector3f& min_m, Eigen::Vector3f& max_m) const;

  /// Checks indices, finiteness and kinds size. On failure writes what is wrong to `error` and
  /// returns false. O(vertices + triangles).
  [[nodiscard]] bool validate(std::string& error) const;
};

}  // namespace saflip::sim
