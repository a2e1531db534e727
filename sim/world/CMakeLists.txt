# saflip_sim_world: the simulated world's ground truth (DESIGN 7) - triangle meshes (procedural
# pit wall and its receded variant, ctest scenes, OBJ/PLY/STL site models via Assimp) ray-cast
# with Embree 3. Host code: Embree and Assimp stay out of core, hal, drivers and rt_loop.
find_package(embree 3 CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)
find_package(Threads REQUIRED)
saflip_add_library(NAME saflip_sim_world
  SOURCES
    src/mesh.cpp
    src/pit_wall.cpp
    src/simple_scenes.cpp
    src/mesh_io.cpp
    src/closest_point.cpp
    src/world.cpp
  DEPENDS Eigen3::Eigen
  PRIVATE_DEPENDS saflip_sim_common embree assimp::assimp Threads::Threads)
