#include "saflip/sim/render/rock_texture.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

namespace saflip::sim {
namespace {

std::uint64_t mix(std::uint64_t x) {  // splitmix64's finaliser
  x ^= x >> 30U;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27U;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31U;
  return x;
}

std::uint64_t hash3(std::int64_t i, std::int64_t j, std::int64_t k, std::uint64_t seed) {
  std::uint64_t h = mix(seed ^ 0x9e3779b97f4a7c15ULL);
  h = mix(h ^ static_cast<std::uint64_t>(i));
  h = mix(h ^ static_cast<std::uint64_t>(j));
  h = mix(h ^ static_cast<std::uint64_t>(k));
  return h;
}

double unit(std::uint64_t h, unsigned shift) {  // [-1, 1) from 16 bits of h
  return static_cast<double>((h >> shift) & 0xffffU) / 32768.0 - 1.0;
}

Eigen::Vector3d gradient(std::int64_t i, std::int64_t j, std::int64_t k, std::uint64_t seed) {
  const std::uint64_t h = hash3(i, j, k, seed);
  return {unit(h, 0), unit(h, 16), unit(h, 32)};
}

double fade(double t) {
  return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

// Rotations that decorrelate the octaves (fixed, irrational-looking angles).
const std::array<Eigen::Matrix3d, 4>& octave_rotations() {
  static const std::array<Eigen::Matrix3d, 4> r = [] {
    std::array<Eigen::Matrix3d, 4> out;
    for (int i = 0; i < 4; ++i) {
      const double a = 0.7 + 1.3 * i;
      out[static_cast<std::size_t>(i)] =
          (Eigen::AngleAxisd(a, Eigen::Vector3d(1.0, 2.0 + i, 3.0 - i).normalized())).toRotationMatrix();
    }
    return out;
  }();
  return r;
}

// Octave sum over wavelengths from `largest_m` down to the pixel footprint.
double fbm(const Eigen::Vector3d& p, std::uint64_t seed, double largest_m, double footprint_m, int max_octaves) {
  double sum = 0.0;
  double norm = 0.0;
  double wavelength = largest_m;
  double amplitude = 1.0;
  const auto& rot = octave_rotations();
  for (int o = 0; o < max_octaves; ++o) {
    // Normalised by every octave's amplitude (root of the sum of squares), so leaving the fine ones out (below) removes
    // detail and never raises the contrast of the coarse ones.
    norm += amplitude * amplitude;
    // Full weight while the wavelength spans >= 4 footprints, none below 2: band-limited.
    const double w = std::clamp(wavelength / footprint_m / 2.0 - 1.0, 0.0, 1.0);
    if (w > 0.0) {
      const Eigen::Vector3d q = rot[static_cast<std::size_t>(o) % rot.size()] * p / wavelength;
      sum += w * amplitude * gradient_noise(q, seed + static_cast<std::uint64_t>(o) * 7919U);
    }
    wavelength /= 2.17;
    amplitude *= 0.8;  // rough rock: fine detail nearly as strong as coarse (features at every scale)
  }
  return norm > 0.0 ? sum / std::sqrt(norm) : 0.0;  // octaves add like independent noises
}

Eigen::Vector3d palette(std::uint64_t h) {
  // Rock greys and browns: a base lightness and a warm or cool tint per stratum.
  const double light = 0.32 + 0.22 * (0.5 + 0.5 * unit(h, 0));
  const double warm = 0.10 * unit(h, 16);
  const double green = 0.04 * unit(h, 32);
  return {light * (1.0 + warm), light * (1.0 + 0.3 * warm + green), light * (1.0 - warm)};
}

}  // namespace

double gradient_noise(const Eigen::Vector3d& p, std::uint64_t seed) {
  const Eigen::Vector3d f(std::floor(p.x()), std::floor(p.y()), std::floor(p.z()));
  const auto i = static_cast<std::int64_t>(f.x());
  const auto j = static_cast<std::int64_t>(f.y());
  const auto k = static_cast<std::int64_t>(f.z());
  const Eigen::Vector3d t = p - f;
  double c[2][2][2];
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      for (int e = 0; e < 2; ++e) {
        c[a][b][e] = gradient(i + a, j + b, k + e, seed).dot(t - Eigen::Vector3d(a, b, e));
      }
    }
  }
  const double u = fade(t.x());
  const double v = fade(t.y());
  const double w = fade(t.z());
  auto lerp = [](double x0, double x1, double s) { return x0 + (x1 - x0) * s; };
  const double x00 = lerp(c[0][0][0], c[1][0][0], u);
  const double x10 = lerp(c[0][1][0], c[1][1][0], u);
  const double x01 = lerp(c[0][0][1], c[1][0][1], u);
  const double x11 = lerp(c[0][1][1], c[1][1][1], u);
  return 1.6 * lerp(lerp(x00, x10, v), lerp(x01, x11, v), w);
}

Eigen::Vector3d surface_albedo(const TextureParams& params, const Eigen::Vector3d& p_map_m, SurfaceKind kind,
                               double footprint_m) {
  footprint_m = std::max(footprint_m, 1e-4);
  const std::uint64_t seed = params.seed;
  Eigen::Vector3d base;
  double contrast = 0.55;
  std::uint64_t detail_seed = seed;
  switch (kind) {
    case SurfaceKind::kGround:
    case SurfaceKind::kBerm: {
      // Gravel and blasted fines: darker, finer, a little warmer than the face.
      const double patch = gradient_noise(p_map_m / 9.0, seed ^ 0x51U);
      base = Eigen::Vector3d(0.30, 0.27, 0.23) * (1.0 + 0.25 * patch);
      contrast = 0.65;
      detail_seed = seed ^ (kind == SurfaceKind::kGround ? 0x6a09e667ULL : 0xbb67ae85ULL);
      break;
    }
    case SurfaceKind::kRoof: {
      const double patch = gradient_noise(p_map_m / 5.0, seed ^ 0x77U);
      base = Eigen::Vector3d(0.45, 0.44, 0.42) * (1.0 + 0.15 * patch);
      contrast = 0.45;
      detail_seed = seed ^ 0x3c6ef372ULL;
      break;
    }
    case SurfaceKind::kFace:
    case SurfaceKind::kUnknown: {
      // Strata: height bands with wandering boundaries, one tint each.
      const double wander = 1.2 * params.strata_thickness_m * gradient_noise(p_map_m / 25.0, seed ^ 0x99U);
      const auto stratum = static_cast<std::int64_t>(std::floor((p_map_m.z() + wander) / params.strata_thickness_m));
      const std::uint64_t h = hash3(stratum, 17, 23, seed);
      base = palette(h);
      contrast = 0.45 + 0.25 * (0.5 + 0.5 * unit(h, 48));
      detail_seed = h;
      break;
    }
  }
  const double n = fbm(p_map_m, detail_seed, params.largest_wavelength_m, footprint_m, 12);
  // Sharper cracks and grains: a second, ridged field at a smaller scale.
  const double ridge = 1.0 - std::abs(fbm(p_map_m, detail_seed ^ 0xabcdefULL, 0.9, footprint_m, 8));
  const double shade = std::clamp(1.0 + contrast * (1.6 * n) - 0.35 * contrast * ridge * ridge, 0.05, 2.0);
  return (base * shade).cwiseMin(1.0).cwiseMax(0.0);
}

}  // namespace saflip::sim
