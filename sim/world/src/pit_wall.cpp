// Procedural open-pit wall: a parametric sheet over (s along the toe line, t along the bench
// profile), so 70-degree faces get as many vertices as berms (a height field over the plan
// would smear them).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "saflip/sim/common/random.hpp"
#include "saflip/sim/world/scenes.hpp"

namespace saflip::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

struct ProfileVertex {
  double u_m = 0.0, z_m = 0.0;
  double nu = 0.0, nz = 1.0;                // profile normal toward the air (mean of adjacent segments)
  SurfaceKind next = SurfaceKind::kGround;  // kind of the segment that starts here
};

struct Breakpoint {
  double u_m, z_m;
  SurfaceKind kind;  // kind of the segment from this point to the next
};

std::vector<Breakpoint> profile_breakpoints(const PitWallParams& p) {
  const double run = p.bench_height_m / std::tan(p.face_angle_deg * kDegToRad);
  std::vector<Breakpoint> b;
  b.push_back({-p.floor_width_m, 0.0, SurfaceKind::kGround});
  double u = 0.0;
  for (int k = 0; k < p.benches; ++k) {
    const double z = k * p.bench_height_m;
    b.push_back({u, z, SurfaceKind::kFace});
    u += run;
    const bool last = k + 1 == p.benches;
    b.push_back({u, z + p.bench_height_m, last ? SurfaceKind::kGround : SurfaceKind::kBerm});
    if (!last) {
      u += p.berm_width_m;
    }
  }
  // The berm end of the last bench is the crest; the last segment is the ground behind it.
  b.push_back({u + p.crest_width_m, p.benches * p.bench_height_m, SurfaceKind::kGround});
  return b;
}

std::vector<ProfileVertex> sample_profile(const PitWallParams& p) {
  const auto breaks = profile_breakpoints(p);
  std::vector<ProfileVertex> out;
  auto seg_normal = [&](std::size_t i) {
    const double du = breaks[i + 1].u_m - breaks[i].u_m;
    const double dz = breaks[i + 1].z_m - breaks[i].z_m;
    const double len = std::hypot(du, dz);
    return std::array<double, 2>{-dz / len, du / len};
  };
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const double du = breaks[i + 1].u_m - breaks[i].u_m;
    const double dz = breaks[i + 1].z_m - breaks[i].z_m;
    const double len = std::hypot(du, dz);
    const int n = std::max(1, static_cast<int>(std::ceil(len / p.resolution_m)));
    const auto nrm = seg_normal(i);
    for (int k = 0; k < n; ++k) {
      const double f = static_cast<double>(k) / n;
      ProfileVertex v{breaks[i].u_m + f * du, breaks[i].z_m + f * dz, nrm[0], nrm[1], breaks[i].kind};
      if (k == 0 && i > 0) {  // a break: mean of both segments' normals
        const auto prev = seg_normal(i - 1);
        const double mu = prev[0] + nrm[0];
        const double mz = prev[1] + nrm[1];
        const double ml = std::hypot(mu, mz);
        v.nu = mu / ml;
        v.nz = mz / ml;
      }
      out.push_back(v);
    }
  }
  const auto last = seg_normal(breaks.size() - 2);
  out.push_back({breaks.back().u_m, breaks.back().z_m, last[0], last[1], SurfaceKind::kGround});
  return out;
}

// Smooth random displacement: a sum of plane waves over (s, z) with random directions, phases
// and wavelengths in [lambda, 3 lambda], scaled to the requested RMS.
class Roughness {
 public:
  Roughness(double rms_m, double wavelength_m, std::uint64_t seed) {
    Rng rng(seed);
    const double amplitude = rms_m * std::sqrt(2.0 / kWaves);
    for (auto& w : waves_) {
      const double dir = rng.uniform(0.0, 2.0 * std::numbers::pi);
      const double k = 2.0 * std::numbers::pi / (wavelength_m * rng.uniform(1.0, 3.0));
      w = {k * std::cos(dir), k * std::sin(dir), rng.uniform(0.0, 2.0 * std::numbers::pi), amplitude};
    }
  }
  [[nodiscard]] double at(double s_m, double z_m) const {
    double sum = 0.0;
    for (const auto& w : waves_) {
      sum += w.a * std::sin(w.ks * s_m + w.kz * z_m + w.phase);
    }
    return sum;
  }

 private:
  static constexpr int kWaves = 8;
  struct Wave {
    double ks, kz, phase, a;
  };
  std::array<Wave, kWaves> waves_{};
};

}  // namespace

std::string validate_pit_wall(const PitWallParams& p) {
  if (p.benches < 1) {
    return "benches must be >= 1";
  }
  if (!(p.face_angle_deg > 0.0 && p.face_angle_deg < 90.0)) {
    return "face_angle_deg must be in (0, 90)";
  }
  if (!(p.bench_height_m > 0.0)) {
    return "bench_height_m must be > 0";
  }
  if (!(p.berm_width_m >= 0.0)) {
    return "berm_width_m must be >= 0";
  }
  if (!(p.length_m > 0.0)) {
    return "length_m must be > 0";
  }
  if (!(p.floor_width_m > 0.0) || !(p.crest_width_m > 0.0)) {
    return "floor_width_m and crest_width_m must be > 0";
  }
  if (!(p.resolution_m > 0.0)) {
    return "resolution_m must be > 0";
  }
  if (!(p.roughness_m >= 0.0) || !(p.roughness_wavelength_m > 0.0)) {
    return "roughness must be >= 0 with a wavelength > 0";
  }
  if (!std::isfinite(p.curvature_per_m)) {
    return "curvature_per_m must be finite";
  }
  if (p.curvature_per_m < 0.0 && -1.0 / p.curvature_per_m <= p.floor_width_m) {
    return "a convex wall's radius must exceed floor_width_m";
  }
  if (std::abs(p.curvature_per_m) * p.length_m > std::numbers::pi) {
    return "the wall may bend at most 180 degrees";
  }
  if (p.benches > 1000) {
    return "benches must be <= 1000";
  }
  const double profile_m = p.floor_width_m + p.crest_width_m +
                           p.benches * (p.berm_width_m + p.bench_height_m / std::sin(p.face_angle_deg * kDegToRad));
  const double vertices = (p.length_m / p.resolution_m + 2.0) * (profile_m / p.resolution_m + 2.0 * p.benches + 2.0);
  if (!(vertices <= kMaxSceneVertices)) {
    return "resolution_m is too fine for the wall's size (more than 4 million vertices)";
  }
  return {};
}

double recession_m(const Recession& r, const PitWallParams& p, double s_m, double z_m) {
  const double x = (s_m - r.centre_s_m) / r.half_width_m;
  if (!(std::abs(x) < 1.0)) {
    return 0.0;
  }
  const double w = 0.5 * (1.0 + std::cos(std::numbers::pi * x));
  const double z_top = p.benches * p.bench_height_m;
  const double zf = std::clamp(z_m / z_top, 0.0, 1.0);
  return r.max_m * w * (1.0 - r.vertical_taper * zf);
}

Eigen::Vector3d pit_wall_inward(const PitWallParams& p, double s_m) {
  const double k = p.curvature_per_m;
  if (k == 0.0) {
    return {0.0, 1.0, 0.0};
  }
  const double phi = s_m * k;
  return {std::sin(phi), std::cos(phi), 0.0};
}

Eigen::Vector3d pit_wall_point(const PitWallParams& p, double s_m, double u_m, double z_m) {
  const double k = p.curvature_per_m;
  Eigen::Vector3d toe(s_m, 0.0, 0.0);
  if (k != 0.0) {
    const double r = 1.0 / k;
    const double phi = s_m * k;
    toe = {r * std::sin(phi), -r + r * std::cos(phi), 0.0};
  }
  return toe + pit_wall_inward(p, s_m) * u_m + Eigen::Vector3d(0.0, 0.0, z_m);
}

double pit_face_u(const PitWallParams& p, double z_m) {
  const double run_per_m = 1.0 / std::tan(p.face_angle_deg * kDegToRad);
  const double z = std::clamp(z_m, 0.0, p.benches * p.bench_height_m);
  int bench = static_cast<int>(std::floor(z / p.bench_height_m));
  bench = std::min(bench, p.benches - 1);
  const double dz = z - bench * p.bench_height_m;
  return bench * (p.bench_height_m * run_per_m + p.berm_width_m) + dz * run_per_m;
}

TriangleMesh make_pit_wall(const PitWallParams& p, const Recession* recession) {
  TriangleMesh mesh;
  if (!validate_pit_wall(p).empty()) {
    return mesh;
  }
  const auto profile = sample_profile(p);
  const int columns = std::max(1, static_cast<int>(std::ceil(p.length_m / p.resolution_m)));
  const Roughness rough(p.roughness_m, p.roughness_wavelength_m, p.seed);
  const auto rows = static_cast<std::uint32_t>(profile.size());
  mesh.vertices_m.reserve(static_cast<std::size_t>(columns + 1) * rows);
  for (int i = 0; i <= columns; ++i) {
    const double s = -0.5 * p.length_m + p.length_m * i / columns;
    const Eigen::Vector3d inward = pit_wall_inward(p, s);
    for (const auto& v : profile) {
      double u = v.u_m;
      if (recession != nullptr && u >= 0.0) {
        u += recession_m(*recession, p, s, v.z_m);
      }
      const double d = p.roughness_m > 0.0 ? rough.at(s, v.z_m) : 0.0;
      Eigen::Vector3d x = pit_wall_point(p, s, u, v.z_m);
      // (nu, nz) is the profile normal toward the air in (u, z); d > 0 moves the vertex out of the rock.
      x += d * (inward * v.nu + Eigen::Vector3d(0.0, 0.0, v.nz));
      mesh.add_vertex(x.cast<float>());
    }
  }
  // Column i runs along the tangent, row j up the profile: tangent x profile points to the air,
  // so (a, b, b+1) is counter-clockwise seen from the air.
  for (int i = 0; i < columns; ++i) {
    for (std::uint32_t j = 0; j + 1 < rows; ++j) {
      const auto a = static_cast<std::uint32_t>(i) * rows + j;
      const auto b = a + rows;
      mesh.add_triangle(a, b, b + 1, profile[j].next);
      mesh.add_triangle(a, b + 1, a + 1, profile[j].next);
    }
  }
  return mesh;
}

}  // namespace saflip::sim
