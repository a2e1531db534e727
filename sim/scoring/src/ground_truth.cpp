#include "saflip/sim/scoring/ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "saflip/sim/common/random.hpp"

namespace saflip::sim {
namespace {

RayHit cast_from(const World& world, const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir, double max_range) {
  Ray r;
  r.origin_m = origin.cast<float>();
  r.direction = unit_dir.cast<float>();
  r.t_max = static_cast<float>(max_range);
  return world.cast(r);
}

}  // namespace

std::optional<double> true_viewing_distance(const World& world, const CameraModel& cam, const core::ViewPose& body,
                                            double max_range_m, int grid) {
  const CameraFrame f(cam, body);
  SurfacePoint sp;
  if (world.nearest(body.p_map_m, max_range_m, sp) && f.in_frustum(sp.p_map_m)) {
    return sp.distance_m;
  }
  // Coarse to fine: an edge-inclusive grid over the image, then twice more over a window of two
  // cells around the best ray (clamped to the image, so the image edges stay sampled).
  const int n = std::max(grid, 3);
  double best = std::numeric_limits<double>::infinity();
  double best_u = 0.0, best_v = 0.0;
  double u0 = -1.0, u1 = 1.0, v0 = -1.0, v1 = 1.0;
  for (int level = 0; level < 3; ++level) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const double u = u0 + (u1 - u0) * i / (n - 1);
        const double v = v0 + (v1 - v0) * j / (n - 1);
        const Eigen::Vector3d d = f.ray(u, v).normalized();
        const RayHit h = cast_from(world, f.origin_m, d, max_range_m);
        if (h.hit() && static_cast<double>(h.distance) < best) {
          best = static_cast<double>(h.distance);
          best_u = u;
          best_v = v;
        }
      }
    }
    if (!std::isfinite(best)) {
      return std::nullopt;
    }
    const double hu = 2.0 * (u1 - u0) / (n - 1);
    const double hv = 2.0 * (v1 - v0) / (n - 1);
    u0 = std::max(-1.0, best_u - hu);
    u1 = std::min(1.0, best_u + hu);
    v0 = std::max(-1.0, best_v - hv);
    v1 = std::min(1.0, best_v + hv);
  }
  return best;
}

bool visible_from(const World& world, const CameraFrame& camera, const Eigen::Vector3d& p_map_m,
                  const Eigen::Vector3d& normal) {
  if (!camera.in_frustum(p_map_m)) {
    return false;
  }
  if (!(normal.dot(camera.origin_m - p_map_m) > 0.0)) {
    return false;  // rock is solid: back faces are hidden
  }
  return !world.occluded(camera.origin_m, p_map_m);
}

std::optional<double> image_overlap(const World& world, const CameraModel& cam, const core::ViewPose& a,
                                    const core::ViewPose& b, double max_range_m, int grid_u, int grid_v) {
  const CameraFrame fa(cam, a);
  const CameraFrame fb(cam, b);
  int hits = 0;
  int seen = 0;
  for (int i = 0; i < grid_u; ++i) {
    for (int j = 0; j < grid_v; ++j) {
      const Eigen::Vector3d d = fa.ray(grid_centre(i, grid_u), grid_centre(j, grid_v)).normalized();
      const RayHit h = cast_from(world, fa.origin_m, d, max_range_m);
      if (!h.hit()) {
        continue;
      }
      ++hits;
      const Eigen::Vector3d p = fa.origin_m + d * static_cast<double>(h.distance);
      if (visible_from(world, fb, p, h.normal.cast<double>())) {
        ++seen;
      }
    }
  }
  if (hits == 0) {
    return std::nullopt;
  }
  return static_cast<double>(seen) / hits;
}

bool RegionOfInterest::contains(const Eigen::Vector3d& p) const {
  if (p.z() < z_min_m || p.z() > z_max_m) {
    return false;
  }
  if (polygon_xy_m.size() < 3) {
    return true;  // no polygon: the whole world in the z band
  }
  bool inside = false;  // even-odd rule
  for (std::size_t i = 0, j = polygon_xy_m.size() - 1; i < polygon_xy_m.size(); j = i++) {
    const Eigen::Vector2d& a = polygon_xy_m[i];
    const Eigen::Vector2d& b = polygon_xy_m[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

std::vector<SurfaceSample> sample_roi_surface(const TriangleMesh& mesh, const RegionOfInterest& roi, double spacing_m,
                                              std::uint64_t seed) {
  std::vector<SurfaceSample> out;
  if (!(spacing_m > 0.0)) {
    return out;
  }
  Rng rng(seed);
  const double per_m2 = 1.0 / (spacing_m * spacing_m);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const SurfaceKind kind = t < mesh.kinds.size() ? mesh.kinds[t] : SurfaceKind::kUnknown;
    if (!roi.kinds.empty() && std::find(roi.kinds.begin(), roi.kinds.end(), kind) == roi.kinds.end()) {
      continue;
    }
    const double expected = mesh.area(t) * per_m2;
    // Stochastic rounding keeps the density right for triangles smaller than one sample.
    const auto n = static_cast<int>(std::floor(expected + rng.uniform()));
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d a = mesh.vertices_m[tri[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices_m[tri[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices_m[tri[2]].cast<double>();
    const Eigen::Vector3d normal = mesh.normal(t);
    for (int k = 0; k < n; ++k) {
      double r1 = rng.uniform();
      double r2 = rng.uniform();
      if (r1 + r2 > 1.0) {  // fold the parallelogram back onto the triangle
        r1 = 1.0 - r1;
        r2 = 1.0 - r2;
      }
      const Eigen::Vector3d p = a + (b - a) * r1 + (c - a) * r2;
      if (roi.contains(p)) {
        out.push_back({p, normal});
      }
    }
  }
  return out;
}

double coverage(const World& world, const CameraModel& cam, std::span<const core::ViewPose> poses,
                std::span<const SurfaceSample> samples, double max_distance_m) {
  if (samples.empty()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  std::size_t seen = 0;
  for (const auto& s : samples) {
    for (const auto& pose : poses) {
      if ((s.p_map_m - pose.p_map_m).norm() > max_distance_m) {
        continue;
      }
      const CameraFrame f(cam, pose);
      if (visible_from(world, f, s.p_map_m, s.normal)) {
        ++seen;
        break;
      }
    }
  }
  return static_cast<double>(seen) / static_cast<double>(samples.size());
}

double min_clearance(const World& world, std::span<const Eigen::Vector3d> path_m, double step_m, double search_radius_m,
                     Eigen::Vector3d* at_m) {
  double best = std::numeric_limits<double>::infinity();
  auto probe = [&](const Eigen::Vector3d& p) {
    SurfacePoint sp;
    if (world.nearest(p, std::min(best, search_radius_m), sp) && sp.distance_m < best) {
      best = sp.distance_m;
      if (at_m != nullptr) {
        *at_m = p;
      }
    }
  };
  if (path_m.size() == 1) {
    probe(path_m[0]);
  }
  for (std::size_t i = 0; i + 1 < path_m.size(); ++i) {
    const Eigen::Vector3d d = path_m[i + 1] - path_m[i];
    const double len = d.norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / std::max(step_m, 1e-3))));
    for (int k = 0; k < n; ++k) {
      probe(path_m[i] + d * (static_cast<double>(k) / n));
    }
  }
  if (path_m.size() > 1) {
    probe(path_m.back());
  }
  return best;
}

double path_length(std::span<const Eigen::Vector3d> path_m) {
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < path_m.size(); ++i) {
    sum += (path_m[i + 1] - path_m[i]).norm();
  }
  return sum;
}

}  // namespace saflip::sim
