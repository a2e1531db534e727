#include "saflip/sim/world/mesh.hpp"

#include <Eigen/Geometry>
#include <limits>

namespace saflip::sim {

std::uint32_t TriangleMesh::add_vertex(const Eigen::Vector3f& p_m) {
  vertices_m.push_back(p_m);
  return static_cast<std::uint32_t>(vertices_m.size() - 1);
}

void TriangleMesh::add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, SurfaceKind kind) {
  triangles.push_back({a, b, c});
  kinds.push_back(kind);
}

void TriangleMesh::add_quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                            const Eigen::Vector3f& d, SurfaceKind kind) {
  const std::uint32_t ia = add_vertex(a);
  const std::uint32_t ib = add_vertex(b);
  const std::uint32_t ic = add_vertex(c);
  const std::uint32_t id = add_vertex(d);
  add_triangle(ia, ib, ic, kind);
  add_triangle(ia, ic, id, kind);
}

void TriangleMesh::append(const TriangleMesh& other) {
  const auto offset = static_cast<std::uint32_t>(vertices_m.size());
  vertices_m.insert(vertices_m.end(), other.vertices_m.begin(), other.vertices_m.end());
  for (std::size_t i = 0; i < other.triangles.size(); ++i) {
    const auto& t = other.triangles[i];
    triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    kinds.push_back(i < other.kinds.size() ? other.kinds[i] : SurfaceKind::kUnknown);
  }
}

Eigen::Vector3d TriangleMesh::normal(std::size_t i) const {
  const auto& t = triangles[i];
  const Eigen::Vector3d a = vertices_m[t[0]].cast<double>();
  const Eigen::Vector3d b = vertices_m[t[1]].cast<double>();
  const Eigen::Vector3d c = vertices_m[t[2]].cast<double>();
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double len = n.norm();
  return len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

double TriangleMesh::area(std::size_t i) const {
  const auto& t = triangles[i];
  const Eigen::Vector3d a = vertices_m[t[0]].cast<double>();
  const Eigen::Vector3d b = vertices_m[t[1]].cast<double>();
  const Eigen::Vector3d c = vertices_m[t[2]].cast<double>();
  return 0.5 * (b - a).cross(c - a).norm();
}

void TriangleMesh::bounds(Eigen::Vector3f& min_m, Eigen::Vector3f& max_m) const {
  min_m.setConstant(std::numeric_limits<float>::infinity());
  max_m.setConstant(-std::numeric_limits<float>::infinity());
  for (const auto& v : vertices_m) {
    min_m = min_m.cwiseMin(v);
    max_m = max_m.cwiseMax(v);
  }
}

bool TriangleMesh::validate(std::string& error) const {
  if (triangles.empty()) {
    error = "mesh has no triangles";
    return false;
  }
  if (kinds.size() != triangles.size()) {
    error = "mesh has " + std::to_string(kinds.size()) + " surface kinds for " + std::to_string(triangles.size()) +
            " triangles";
    return false;
  }
  for (std::size_t i = 0; i < vertices_m.size(); ++i) {
    if (!vertices_m[i].allFinite()) {
      error = "vertex " + std::to_string(i) + " is not finite";
      return false;
    }
  }
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    for (const std::uint32_t v : triangles[i]) {
      if (v >= vertices_m.size()) {
        error = "triangle " + std::to_string(i) + " refers to vertex " + std::to_string(v) + " of " +
                std::to_string(vertices_m.size());
        return false;
      }
    }
  }
  return true;
}

}  // namespace saflip::sim
