#include "saflip/sim/reconstruct/cloud_score.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace saflip::sim {
namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) {
    return 0.0;
  }
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

std::int64_t cell_key(std::int64_t x, std::int64_t y, std::int64_t z) {
  return (x * 73856093) ^ (y * 19349663) ^ (z * 83492791);
}

}  // namespace

CloudScore score_cloud(const World& truth, std::span<const Eigen::Vector3d> cloud, std::span<const SurfaceSample> roi,
                       double radius_m, double max_distance_m) {
  CloudScore s;
  s.points = cloud.size();
  s.distances_m.reserve(cloud.size());
  double sum = 0.0;
  for (const auto& p : cloud) {
    SurfacePoint sp;
    const double d = truth.nearest(p, max_distance_m, sp) ? sp.distance_m : max_distance_m;
    s.distances_m.push_back(d);
    sum += d;
  }
  if (!cloud.empty()) {
    s.c2m_mean_m = sum / static_cast<double>(cloud.size());
    s.c2m_median_m = percentile(s.distances_m, 0.5);
    s.c2m_p95_m = percentile(s.distances_m, 0.95);
  }
  // Coverage: a hash grid of the cloud with cells one radius wide; a sample is covered when a
  // point in its 27 neighbouring cells is within the radius.
  std::unordered_multimap<std::int64_t, std::size_t> grid;
  grid.reserve(cloud.size());
  auto cell = [radius_m](double v) { return static_cast<std::int64_t>(std::floor(v / radius_m)); };
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    grid.emplace(cell_key(cell(cloud[i].x()), cell(cloud[i].y()), cell(cloud[i].z())), i);
  }
  std::size_t covered = 0;
  const double r2 = radius_m * radius_m;
  for (const auto& sample : roi) {
    const Eigen::Vector3d& q = sample.p_map_m;
    bool hit = false;
    for (int dx = -1; dx <= 1 && !hit; ++dx) {
      for (int dy = -1; dy <= 1 && !hit; ++dy) {
        for (int dz = -1; dz <= 1 && !hit; ++dz) {
          const auto range = grid.equal_range(cell_key(cell(q.x()) + dx, cell(q.y()) + dy, cell(q.z()) + dz));
          for (auto it = range.first; it != range.second; ++it) {
            if ((cloud[it->second] - q).squaredNorm() <= r2) {
              hit = true;
              break;
            }
          }
        }
      }
    }
    covered += hit ? 1U : 0U;
  }
  s.roi_coverage = roi.empty() ? 0.0 : static_cast<double>(covered) / static_cast<double>(roi.size());
  return s;
}

bool align_cameras(std::span<const Eigen::Vector3d> model, std::span<const Eigen::Vector3d> truth,
                   CameraAlignment& out) {
  out = CameraAlignment{};
  if (model.size() != truth.size() || model.size() < 3) {
    return false;
  }
  Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(model.size()));
  Eigen::Matrix3Xd dst(3, static_cast<Eigen::Index>(truth.size()));
  for (std::size_t i = 0; i < model.size(); ++i) {
    src.col(static_cast<Eigen::Index>(i)) = model[i];
    dst.col(static_cast<Eigen::Index>(i)) = truth[i];
  }
  // Degenerate when the model's centres are (nearly) one point.
  const Eigen::Vector3d mean = src.rowwise().mean();
  if ((src.colwise() - mean).norm() < 1e-9) {
    return false;
  }
  out.T_truth_model = Eigen::umeyama(src, dst, true);
  out.scale = out.T_truth_model.block<3, 1>(0, 0).norm();
  out.cameras = model.size();
  double sum = 0.0;
  for (std::size_t i = 0; i < model.size(); ++i) {
    const Eigen::Vector3d p = (out.T_truth_model * model[i].homogeneous()).head<3>();
    const double e = (p - truth[i]).norm();
    sum += e;
    out.position_error_max_m = std::max(out.position_error_max_m, e);
  }
  out.position_error_mean_m = sum / static_cast<double>(model.size());
  return std::isfinite(out.position_error_mean_m);
}

}  // namespace saflip::sim
