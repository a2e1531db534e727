#pragma once
// Site models from files (DESIGN 7): OBJ, PLY and STL read with Assimp; OBJ written by hand so a
// procedural world can be opened in any viewer. Host code; allocates; any thread.

#include <string>

#include "saflip/sim/world/mesh.hpp"

namespace saflip::sim {

struct MeshLoadOptions {
  double scale = 1.0;  // file units to metres
  bool y_up = false;   // true for files exported Y-up (many DCC tools): rotated to Z-up ENU
};

/// Loads every mesh of the file, with node transforms applied, into one TriangleMesh in map
/// coordinates. Triangles are all SurfaceKind::kUnknown. Returns false with a message naming the
/// file and what was wrong (unreadable, no triangles, non-finite vertex). O(file size).
bool load_mesh_file(const std::string& path, const MeshLoadOptions& options, TriangleMesh& out, std::string& error);

/// Writes the mesh as Wavefront OBJ (vertices and faces only). Returns false with a message on
/// an I/O error. O(mesh).
bool write_obj(const std::string& path, const TriangleMesh& mesh, std::string& error);

}  // namespace saflip::sim
