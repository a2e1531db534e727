// The ctest scenario worlds: plane wall (optionally with a gap) and a box building.
#include <algorithm>
#include <cmath>
#include <string>

#include "saflip/sim/world/scenes.hpp"

namespace saflip::sim {
namespace {

// Splits the rectangle origin + [0,1]*edge_u + [0,1]*edge_v into cells of at most `res` metres;
// edge_u x edge_v must point to the air.
void add_grid(TriangleMesh& mesh, const Eigen::Vector3d& origin, const Eigen::Vector3d& edge_u,
              const Eigen::Vector3d& edge_v, double res, SurfaceKind kind) {
  const int nu = std::max(1, static_cast<int>(std::ceil(edge_u.norm() / res)));
  const int nv = std::max(1, static_cast<int>(std::ceil(edge_v.norm() / res)));
  const auto base = static_cast<std::uint32_t>(mesh.vertices_m.size());
  for (int i = 0; i <= nu; ++i) {
    for (int j = 0; j <= nv; ++j) {
      const Eigen::Vector3d x =
          origin + edge_u * (static_cast<double>(i) / nu) + edge_v * (static_cast<double>(j) / nv);
      mesh.add_vertex(x.cast<float>());
    }
  }
  const auto stride = static_cast<std::uint32_t>(nv + 1);
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const std::uint32_t a = base + static_cast<std::uint32_t>(i) * stride + static_cast<std::uint32_t>(j);
      mesh.add_triangle(a, a + stride, a + stride + 1, kind);
      mesh.add_triangle(a, a + stride + 1, a + 1, kind);
    }
  }
}

bool positive(double v) {
  return v > 0.0 && std::isfinite(v);
}

// Vertices of a grid over a w x h rectangle at resolution r.
double grid_vertices(double w, double h, double r) {
  return (w / r + 2.0) * (h / r + 2.0);
}

}  // namespace

std::string validate_plane_wall(const PlaneWallParams& p) {
  if (!positive(p.width_m) || !positive(p.height_m) || !positive(p.ground_depth_m)) {
    return "width_m, height_m and ground_depth_m must be > 0";
  }
  if (!positive(p.resolution_m)) {
    return "resolution_m must be > 0";
  }
  if (!(p.gap_width_m >= 0.0) || !std::isfinite(p.gap_centre_x_m)) {
    return "gap_width_m must be >= 0 and gap_centre_x_m finite";
  }
  if (p.gap_width_m >= p.width_m) {
    return "gap_width_m must be smaller than width_m";
  }
  const double v = grid_vertices(p.width_m, p.height_m + p.ground_depth_m, p.resolution_m);
  if (!(v <= kMaxSceneVertices)) {
    return "resolution_m is too fine for the wall's size (more than 4 million vertices)";
  }
  return {};
}

std::string validate_building(const BuildingParams& p) {
  if (!(p.x_max_m > p.x_min_m) || !(p.y_max_m > p.y_min_m) || !std::isfinite(p.x_max_m - p.x_min_m) ||
      !std::isfinite(p.y_max_m - p.y_min_m)) {
    return "the footprint needs x_max_m > x_min_m and y_max_m > y_min_m";
  }
  if (!positive(p.height_m) || !(p.ground_margin_m >= 0.0) || !std::isfinite(p.ground_margin_m)) {
    return "height_m must be > 0 and ground_margin_m >= 0";
  }
  if (!positive(p.resolution_m)) {
    return "resolution_m must be > 0";
  }
  const double dx = p.x_max_m - p.x_min_m;
  const double dy = p.y_max_m - p.y_min_m;
  const double v =
      grid_vertices(2 * (dx + dy), p.height_m, p.resolution_m) + grid_vertices(dx, dy, p.resolution_m) +
      grid_vertices(dx + 2 * p.ground_margin_m, dy + 2 * p.ground_margin_m, std::max(p.resolution_m, 20.0));
  if (!(v <= kMaxSceneVertices)) {
    return "resolution_m is too fine for the building's size (more than 4 million vertices)";
  }
  return {};
}

TriangleMesh make_plane_wall(const PlaneWallParams& p) {
  TriangleMesh mesh;
  if (!validate_plane_wall(p).empty()) {
    return mesh;
  }
  const double x0 = -0.5 * p.width_m;
  const double x1 = 0.5 * p.width_m;
  const Eigen::Vector3d up(0.0, 0.0, p.height_m);
  // Wall segments: facing -y means edge_u = +x, edge_v = +z (x cross z = -y).
  auto add_wall = [&](double xa, double xb) {
    if (xb - xa <= 0.0) {
      return;
    }
    add_grid(mesh, {xa, 0.0, 0.0}, {xb - xa, 0.0, 0.0}, up, p.resolution_m, SurfaceKind::kFace);
    add_grid(mesh, {xa, -p.ground_depth_m, 0.0}, {xb - xa, 0.0, 0.0}, {0.0, p.ground_depth_m, 0.0}, p.resolution_m,
             SurfaceKind::kGround);
  };
  if (p.gap_width_m > 0.0) {
    const double g0 = std::clamp(p.gap_centre_x_m - 0.5 * p.gap_width_m, x0, x1);
    const double g1 = std::clamp(p.gap_centre_x_m + 0.5 * p.gap_width_m, x0, x1);
    add_wall(x0, g0);
    add_wall(g1, x1);
  } else {
    add_wall(x0, x1);
  }
  return mesh;
}

TriangleMesh make_building(const BuildingParams& p) {
  TriangleMesh mesh;
  if (!validate_building(p).empty()) {
    return mesh;
  }
  const double r = p.resolution_m;
  const Eigen::Vector3d up(0.0, 0.0, p.height_m);
  const double dx = p.x_max_m - p.x_min_m;
  const double dy = p.y_max_m - p.y_min_m;
  // Outward normals: south -y, east +x, north +y, west -x (edge_u x up points outward).
  add_grid(mesh, {p.x_min_m, p.y_min_m, 0.0}, {dx, 0.0, 0.0}, up, r, SurfaceKind::kFace);
  add_grid(mesh, {p.x_max_m, p.y_min_m, 0.0}, {0.0, dy, 0.0}, up, r, SurfaceKind::kFace);
  add_grid(mesh, {p.x_max_m, p.y_max_m, 0.0}, {-dx, 0.0, 0.0}, up, r, SurfaceKind::kFace);
  add_grid(mesh, {p.x_min_m, p.y_max_m, 0.0}, {0.0, -dy, 0.0}, up, r, SurfaceKind::kFace);
  add_grid(mesh, {p.x_min_m, p.y_min_m, p.height_m}, {dx, 0.0, 0.0}, {0.0, dy, 0.0}, r, SurfaceKind::kRoof);
  const double m = p.ground_margin_m;
  add_grid(mesh, {p.x_min_m - m, p.y_min_m - m, 0.0}, {dx + 2 * m, 0.0, 0.0}, {0.0, dy + 2 * m, 0.0}, std::max(r, 20.0),
           SurfaceKind::kGround);
  return mesh;
}

}  // namespace saflip::sim
