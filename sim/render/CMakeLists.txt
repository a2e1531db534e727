# saflip_sim_render: the inspection camera's images rendered from the simulator's Embree scene
# (procedural rock texture, sun and shadows, the mission's camera model, noise, motion blur),
# written as PNG with libpng, and the capture set a photogrammetry tool reads (COLMAP's text
# model, a CSV, the true surface as PLY).
find_package(PNG REQUIRED)
saflip_add_library(NAME saflip_sim_render
  SOURCES
    src/intrinsics.cpp
    src/rock_texture.cpp
    src/renderer.cpp
    src/png_io.cpp
    src/capture_set.cpp
  DEPENDS saflip_sim_world saflip_sim_common saflip_sim_scoring saflip_core
  PRIVATE_DEPENDS PNG::PNG)
