#pragma once
// Procedural worlds (DESIGN 7): the open-pit wall with benches, its *receded* variant, and the
// simple scenes the ctest scenarios fly (plane wall, external building corner, wall with a gap).
//
// Pit-wall coordinates: the wall runs along its plan curve, parameter s (metres along the toe
// line, s = 0 at the map origin, tangent +x there). u is the horizontal distance from the toe into
// the rock (along the plan normal, +y at s = 0) and z is height above the pit floor (z = 0). The
// pit, where the vehicle flies, is at u < 0. With curvature k > 0 the toe line is an arc of radius
// 1/k bending around the pit (a concave pit wall, the usual case); k < 0 bends it the other way.
//
// Host code: every function allocates its result; O(size of the mesh); any thread.

#include <Eigen/Core>
#include <cstdint>

#include "saflip/sim/world/mesh.hpp"

namespace saflip::sim {

/// Bench geometry. Defaults: a hard-rock open pit (12 m benches, 70 deg faces, 8 m berms).
struct PitWallParams {
  double bench_height_m = 12.0;
  double face_angle_deg = 70.0;  // face inclination from horizontal
  double berm_width_m = 8.0;
  int benches = 3;
  double length_m = 240.0;       // along the toe line, centred on s = 0
  double floor_width_m = 60.0;   // flat pit floor in front of the toe
  double crest_width_m = 20.0;   // flat ground behind the top crest
  double curvature_per_m = 0.0;  // 1 / plan radius of the toe line
  double roughness_m = 0.3;      // RMS displacement along the surface normal
  double roughness_wavelength_m = 6.0;
  double resolution_m = 2.0;  // largest triangle edge before roughness
  std::uint64_t seed = 1;
};

/// Face recession since the model the landmarks were drawn on: every vertex at u >= 0 moves
/// back (+u) by D(s, z) = max_m * w(s) * (1 - vertical_taper * z / z_top), with w a raised
/// cosine of half-width half_width_m around centre_s_m. Smooth, so the face stays a face; the
/// pit floor (u < 0) does not move.
struct Recession {
  double max_m = 8.0;
  double centre_s_m = 0.0;
  double half_width_m = 100.0;
  double vertical_taper = 0.25;
};

/// The recession D(s, z) in metres (>= 0). O(1), no allocation.
double recession_m(const Recession& r, const PitWallParams& p, double s_m, double z_m);

/// The pit wall mesh; `recession` null gives the model the landmarks were drawn on.
/// Returns an empty mesh when a parameter is out of range (benches < 1, face angle not in
/// (0, 90), non-positive sizes): check with validate_pit_wall first to get the reason.
TriangleMesh make_pit_wall(const PitWallParams& p, const Recession* recession = nullptr);

/// Why `p` cannot make a wall, or empty when it can (also refuses meshes over kMaxSceneVertices).
std::string validate_pit_wall(const PitWallParams& p);

/// Generated scenes larger than this are refused rather than allocated (a typo in a resolution
/// must not exhaust memory): 4 million vertices, about 100 MB of mesh and BVH.
inline constexpr double kMaxSceneVertices = 4.0e6;

/// Map position of wall coordinates (s, u, z), before roughness and recession. O(1).
Eigen::Vector3d pit_wall_point(const PitWallParams& p, double s_m, double u_m, double z_m);
/// Horizontal unit normal of the plan curve at s, pointing into the rock (+u). O(1).
Eigen::Vector3d pit_wall_inward(const PitWallParams& p, double s_m);
/// u of the nominal (smooth, unreceded) surface at height z: on the face of the bench that
/// contains z; the berm's inner edge when z is exactly a berm height. z is clamped to the wall. O(benches).
double pit_face_u(const PitWallParams& p, double z_m);

/// A vertical rectangular wall in the plane y = 0 facing -y, x in [-width/2, width/2],
/// z in [0, height], with the ground z = 0 in front of it (y in [-ground_depth, 0]).
/// A gap (gap_width_m > 0) removes x in [gap_centre - w/2, gap_centre + w/2] at every height,
/// leaving nothing behind it: a wall the planner can see through.
struct PlaneWallParams {
  double width_m = 160.0;
  double height_m = 40.0;
  double ground_depth_m = 80.0;
  double gap_width_m = 0.0;
  double gap_centre_x_m = 0.0;
  double resolution_m = 10.0;  // wall split into cells this size (keeps triangles small)
};
/// Why `p` cannot make a wall (non-positive sizes, gap outside the wall, too many vertices), or empty.
std::string validate_plane_wall(const PlaneWallParams& p);
/// Empty mesh when validate_plane_wall refuses `p`.
TriangleMesh make_plane_wall(const PlaneWallParams& p);

/// A box building standing on the ground: footprint [x_min, x_max] x [y_min, y_max], walls up to
/// height, flat roof, ground z = 0 extending ground_margin around it. Its four vertical edges
/// are external 90-degree corners, as in the paper's outdoor experiment.
struct BuildingParams {
  double x_min_m = 0.0, x_max_m = 40.0;
  double y_min_m = 0.0, y_max_m = 40.0;
  double height_m = 30.0;
  double ground_margin_m = 80.0;
  double resolution_m = 10.0;
};
/// Why `p` cannot make a building (empty footprint, non-positive sizes, too many vertices), or empty.
std::string validate_building(const BuildingParams& p);
/// Empty mesh when validate_building refuses `p`.
TriangleMesh make_building(const BuildingParams& p);

}  // namespace saflip::sim
