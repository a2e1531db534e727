#include "saflip/sim/world/mesh_io.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cstdio>
#include <fstream>

namespace saflip::sim {
namespace {

void add_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, const MeshLoadOptions& opt,
              TriangleMesh& out) {
  const aiMatrix4x4 to_root = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const auto base = static_cast<std::uint32_t>(out.vertices_m.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = to_root * mesh.mVertices[v];
      const double x = static_cast<double>(p.x) * opt.scale;
      const double y = static_cast<double>(p.y) * opt.scale;
      const double z = static_cast<double>(p.z) * opt.scale;
      // Y-up files: (x, y, z)_file -> (x, -z, y)_ENU keeps the frame right-handed.
      out.add_vertex(opt.y_up ? Eigen::Vector3f(static_cast<float>(x), static_cast<float>(-z), static_cast<float>(y))
                              : Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)));
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {
        continue;  // points and lines left by triangulation
      }
      out.add_triangle(base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2],
                       SurfaceKind::kUnknown);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    add_node(scene, *node.mChildren[c], to_root, opt, out);
  }
}

}  // namespace

bool load_mesh_file(const std::string& path, const MeshLoadOptions& options, TriangleMesh& out, std::string& error) {
  out = TriangleMesh{};
  if (!(options.scale > 0.0)) {
    error = path + ": scale must be > 0";
    return false;
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                     aiProcess_SortByPType | aiProcess_ValidateDataStructure);
  if (scene == nullptr || scene->mRootNode == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    error = path + ": cannot read a mesh (expected OBJ, PLY or STL): " + importer.GetErrorString();
    return false;
  }
  add_node(*scene, *scene->mRootNode, aiMatrix4x4(), options, out);
  std::string why;
  if (!out.validate(why)) {
    error = path + ": " + why;
    out = TriangleMesh{};
    return false;
  }
  return true;
}

bool write_obj(const std::string& path, const TriangleMesh& mesh, std::string& error) {
  std::ofstream f(path);
  if (!f) {
    error = path + ": cannot open for writing";
    return false;
  }
  f << "# saflip world mesh: map frame (ENU), metres\n";
  char line[128];
  for (const auto& v : mesh.vertices_m) {
    std::snprintf(line, sizeof line, "v %.4f %.4f %.4f\n", static_cast<double>(v.x()), static_cast<double>(v.y()),
                  static_cast<double>(v.z()));
    f << line;
  }
  for (const auto& t : mesh.triangles) {
    f << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  }
  f.close();
  if (!f) {
    error = path + ": write failed";
    return false;
  }
  return true;
}

}  // namespace saflip::sim
