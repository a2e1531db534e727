// Site models: OBJ, PLY and STL files read through Assimp, and bad files refused by name.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "saflip/sim/world/mesh_io.hpp"
#include "saflip/sim/world/scenes.hpp"
#include "saflip/sim/world/world.hpp"

namespace saflip::sim {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("saflip_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
}

// A 10 m x 10 m square wall at y = 5 facing -y, as two triangles.
const char* kPly =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
    "0 5 0\n10 5 0\n10 5 10\n0 5 10\n3 0 1 2\n3 0 2 3\n";
const char* kStl =
    "solid wall\n"
    "facet normal 0 -1 0\nouter loop\nvertex 0 5 0\nvertex 10 5 0\nvertex 10 5 10\nendloop\nendfacet\n"
    "facet normal 0 -1 0\nouter loop\nvertex 0 5 0\nvertex 10 5 10\nvertex 0 5 10\nendloop\nendfacet\n"
    "endsolid wall\n";

float hit_from_origin_side(const TriangleMesh& m) {
  std::string error;
  const auto w = World::create(m, error);
  EXPECT_NE(w, nullptr) << error;
  if (w == nullptr) {
    return -1.0F;
  }
  Ray r;
  r.origin_m = {5.0F, -1.0F, 5.0F};
  r.direction = {0.0F, 1.0F, 0.0F};
  return w->cast(r).distance;
}

TEST(MeshIo, GivenAPlyAndAnStlOfTheSameWallWhenLoadedThenBothCastTheSameHit) {
  for (const auto& [name, text] : {std::pair{"wall.ply", kPly}, std::pair{"wall.stl", kStl}}) {
    const std::string path = temp_path(name);
    write_text(path, text);
    TriangleMesh m;
    std::string error;
    ASSERT_TRUE(load_mesh_file(path, {}, m, error)) << error;
    EXPECT_EQ(m.triangle_count(), 2U) << name;
    EXPECT_NEAR(hit_from_origin_side(m), 6.0F, 1e-5F) << name;
    std::filesystem::remove(path);
  }
}

TEST(MeshIo, GivenAProceduralWallWrittenAsObjWhenLoadedBackThenItHasTheSameTriangles) {
  PitWallParams p;
  p.length_m = 40.0;
  p.benches = 1;
  const TriangleMesh original = make_pit_wall(p);
  const std::string path = temp_path("pit.obj");
  std::string error;
  ASSERT_TRUE(write_obj(path, original, error)) << error;
  TriangleMesh loaded;
  ASSERT_TRUE(load_mesh_file(path, {}, loaded, error)) << error;
  EXPECT_EQ(loaded.triangle_count(), original.triangle_count());
  Eigen::Vector3f a0, a1, b0, b1;
  original.bounds(a0, a1);
  loaded.bounds(b0, b1);
  EXPECT_LT((a0 - b0).norm(), 1e-3F);
  EXPECT_LT((a1 - b1).norm(), 1e-3F);
  std::filesystem::remove(path);
}

TEST(MeshIo, GivenAYUpFileWithAScaleWhenLoadedThenItIsTurnedToZUpMetres) {
  // The same wall authored Y-up in centimetres: up is file +y, the wall plane is file z = -500.
  const std::string path = temp_path("yup.obj");
  write_text(path, "v 0 0 -500\nv 1000 0 -500\nv 1000 1000 -500\nv 0 1000 -500\nf 1 2 3\nf 1 3 4\n");
  TriangleMesh m;
  std::string error;
  ASSERT_TRUE(load_mesh_file(path, {0.01, true}, m, error)) << error;
  Eigen::Vector3f lo, hi;
  m.bounds(lo, hi);
  EXPECT_NEAR(lo.y(), 5.0F, 1e-5F);
  EXPECT_NEAR(hi.z(), 10.0F, 1e-5F);
  EXPECT_NEAR(hit_from_origin_side(m), 6.0F, 1e-5F);
  std::filesystem::remove(path);
}

TEST(MeshIo, GivenAMissingOrGarbageFileWhenLoadedThenItFailsNamingTheFile) {
  TriangleMesh m;
  std::string error;
  EXPECT_FALSE(load_mesh_file("/nonexistent/site.obj", {}, m, error));
  EXPECT_NE(error.find("/nonexistent/site.obj"), std::string::npos) << error;
  const std::string path = temp_path("garbage.ply");
  write_text(path, "ply\nformat ascii 1.0\nelement vertex 3\nend_header\nnot numbers at all\n");
  error.clear();
  EXPECT_FALSE(load_mesh_file(path, {}, m, error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_EQ(m.triangle_count(), 0U);
  error.clear();
  EXPECT_FALSE(load_mesh_file(path, {-1.0, false}, m, error));
  EXPECT_NE(error.find("scale"), std::string::npos) << error;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace saflip::sim
