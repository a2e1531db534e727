#pragma once
// A procedural surface texture for the simulated camera (issue "does the inspection
// reconstruct?"): rich enough for feature matching at every scale an inspection flight sees,
// never periodic, and different on every stratum of rock, on berms and floors, and on buildings.
//
// Albedo is solid (3D) gradient noise summed over octaves from metres down to centimetres, each
// octave rotated and with a non-integer lacunarity so no lattice lines up, on a lattice hashed
// with 64-bit integers (no repetition over any site's extent). The rock's colour and contrast
// follow strata: bands in height whose boundaries wander with a low-frequency noise, each band
// hashed to its own tint, so neighbouring benches look different. Octaves finer than the pixel's
// footprint on the surface fade out (band-limited), so the same patch looks the same from two
// viewpoints and the image does not alias.
//
// Host code: no allocation, O(octaves) per call, any thread.

#include <Eigen/Core>
#include <cstdint>

#include "saflip/sim/world/mesh.hpp"

namespace saflip::sim {

struct TextureParams {
  std::uint64_t seed = 1;
  double largest_wavelength_m = 6.0;
  double strata_thickness_m = 3.5;
};

/// Gradient noise in [-1, 1] (approximately), continuous, at p (metres). Exposed for its test.
double gradient_noise(const Eigen::Vector3d& p, std::uint64_t seed);

/// Linear RGB albedo in [0, 1] of the surface of kind `kind` at p, as seen by a pixel whose
/// footprint on the surface is `footprint_m` across.
Eigen::Vector3d surface_albedo(const TextureParams& params, const Eigen::Vector3d& p_map_m, SurfaceKind kind,
                               double footprint_m);

}  // namespace saflip::sim
