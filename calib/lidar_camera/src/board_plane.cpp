#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "saflip/calib/lidar_camera.hpp"

namespace saflip::calib {
namespace {

// splitmix64: reproducible on every standard library.
struct Bits {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
};

// Extents of points along the plane's two in-plane principal axes, larger first.
Eigen::Vector2d in_plane_extents(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) {
    c += p;
  }
  c /= static_cast<double>(pts.size());
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) {
    S += (p - c) * (p - c).transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
  const Eigen::Vector3d a1 = es.eigenvectors().col(2);
  const Eigen::Vector3d a2 = es.eigenvectors().col(1);
  double lo1 = 1e300;
  double hi1 = -1e300;
  double lo2 = 1e300;
  double hi2 = -1e300;
  for (const auto& p : pts) {
    const double x = a1.dot(p - c);
    const double y = a2.dot(p - c);
    lo1 = std::min(lo1, x);
    hi1 = std::max(hi1, x);
    lo2 = std::min(lo2, y);
    hi2 = std::max(hi2, y);
  }
  return {hi1 - lo1, hi2 - lo2};
}

// Connected patches of points: cells of `cell_m` that touch (26-neighbourhood) join one patch.
// A plane through the board also passes through the ground and wall along lines; only the
// patch on the board may be taken for it. O(points).
std::vector<std::vector<Eigen::Vector3d>> patches(const std::vector<Eigen::Vector3d>& pts, double cell_m) {
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells;
  auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return (x + (1 << 20)) * (std::int64_t{1} << 42) + (y + (1 << 20)) * (std::int64_t{1} << 21) + (z + (1 << 20));
  };
  // Cells clamped to +-2^19 so the key never overflows, whatever the coordinates (a region of
  // 100 km at 0.2 m cells is still inside).
  auto cell = [&](double v) { return static_cast<int>(std::clamp(std::floor(v / cell_m), -524288.0, 524287.0)); };
  auto cell_of = [&](const Eigen::Vector3d& p) { return Eigen::Vector3i(cell(p.x()), cell(p.y()), cell(p.z())); };
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3i c = cell_of(pts[i]);
    cells[key(c.x(), c.y(), c.z())].push_back(i);
  }
  std::unordered_map<std::int64_t, bool> seen;
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (const auto& [k0, idx0] : cells) {
    if (seen[k0]) {
      continue;
    }
    std::vector<Eigen::Vector3d> patch;
    std::vector<Eigen::Vector3i> stack = {cell_of(pts[idx0.front()])};
    seen[k0] = true;
    while (!stack.empty()) {
      const Eigen::Vector3i c = stack.back();
      stack.pop_back();
      for (std::size_t i : cells[key(c.x(), c.y(), c.z())]) {
        patch.push_back(pts[i]);
      }
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) {
            const std::int64_t k = key(c.x() + dx, c.y() + dy, c.z() + dz);
            const auto it = cells.find(k);
            if (it != cells.end() && !seen[k]) {
              seen[k] = true;
              stack.emplace_back(c.x() + dx, c.y() + dy, c.z() + dz);
            }
          }
        }
      }
    }
    out.push_back(std::move(patch));
  }
  return out;
}

}  // namespace

Plane fit_plane(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) {
    c += p;
  }
  c /= static_cast<double>(std::max<std::size_t>(1, pts.size()));
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) {
    S += (p - c) * (p - c).transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S);
  Plane pl;
  pl.n = es.eigenvectors().col(0);
  pl.d = pl.n.dot(c);
  if (pl.d < 0.0) {
    pl.n = -pl.n;
    pl.d = -pl.d;
  }
  return pl;
}

bool find_board_points(const std::vector<Eigen::Vector3f>& scan, double board_w_m, double board_h_m,
                       const SegmentOptions& opt, std::vector<Eigen::Vector3d>& board_pts, Plane& plane,
                       std::string& why) {
  std::vector<Eigen::Vector3d> pts;
  for (const auto& pf : scan) {
    const Eigen::Vector3d p = pf.cast<double>();
    if (p.allFinite() && (p.array() >= opt.region_min_m.array()).all() &&
        (p.array() <= opt.region_max_m.array()).all()) {
      pts.push_back(p);
    }
  }
  const double W = std::max(board_w_m, board_h_m);
  const double H = std::min(board_w_m, board_h_m);
  Bits rng{opt.seed};
  std::string tried;
  for (int attempt = 0; attempt < opt.max_planes; ++attempt) {
    if (pts.size() < 30) {
      break;
    }
    // Score candidate planes on a subsample; count the best one's inliers on all points.
    const std::size_t sample = std::min<std::size_t>(pts.size(), 3000);
    std::vector<std::size_t> sub(sample);
    for (auto& s : sub) {
      s = rng.below(pts.size());
    }
    Plane best;
    std::size_t best_count = 0;
    for (int it = 0; it < opt.iterations; ++it) {
      const Eigen::Vector3d& a = pts[rng.below(pts.size())];
      const Eigen::Vector3d& b = pts[rng.below(pts.size())];
      const Eigen::Vector3d& c = pts[rng.below(pts.size())];
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (n.norm() < 1e-9) {
        continue;
      }
      Plane cand{n.normalized(), 0.0};
      cand.d = cand.n.dot(a);
      std::size_t count = 0;
      for (std::size_t s : sub) {
        count += std::abs(cand.n.dot(pts[s]) - cand.d) < opt.inlier_m ? 1U : 0U;
      }
      if (count > best_count) {
        best_count = count;
        best = cand;
      }
    }
    std::vector<Eigen::Vector3d> in;
    std::vector<Eigen::Vector3d> out;
    for (const auto& p : pts) {
      (std::abs(best.n.dot(p) - best.d) < opt.inlier_m ? in : out).push_back(p);
    }
    if (in.size() < 30) {
      break;
    }
    for (std::vector<Eigen::Vector3d>& patch : patches(in, opt.patch_cell_m)) {
      if (patch.size() < 30) {
        continue;
      }
      const Eigen::Vector2d ext = in_plane_extents(patch);
      // The scan lines' principal axes need not follow the board's edges (a board turned about
      // its normal): no extent may exceed the board's diagonal, and the patch must fill enough.
      const double diagonal = std::hypot(W, H) + opt.size_tolerance_m;
      const bool fits =
          ext.x() <= diagonal && ext.y() <= diagonal && ext.x() >= opt.min_fill * W && ext.y() >= opt.min_fill * H;
      if (!fits) {
        char buf[120];
        std::snprintf(buf, sizeof buf, "%s%.2f x %.2f m (%zu points)", tried.empty() ? "" : ", ", ext.x(), ext.y(),
                      patch.size());
        tried += buf;
        continue;
      }
      in = std::move(patch);
      plane = fit_plane(in);
      // Refit once with the refined plane's inliers.
      std::vector<Eigen::Vector3d> refined;
      for (const auto& p : in) {
        if (std::abs(plane.n.dot(p) - plane.d) < opt.inlier_m) {
          refined.push_back(p);
        }
      }
      plane = fit_plane(refined);
      board_pts = std::move(refined);
      return true;
    }
    pts = std::move(out);
  }
  char buf[200];
  std::snprintf(buf, sizeof buf, "no plane of the board's %.2f x %.2f m in the search region", W, H);
  why = std::string(buf) + (tried.empty() ? " (too few points there)" : " (planes found: " + tried + ")");
  return false;
}

}  // namespace saflip::calib
