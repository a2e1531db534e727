# The simulated camera's images and capture set (sim/render) and the reconstruction's scoring
# pieces (sim/reconstruct). The COLMAP end-to-end runs are in tests/recon (label recon).
saflip_add_test(NAME test_sim_render SOURCES test_render.cpp
  LIBS saflip_sim_reconstruct saflip_sim_render saflip_sim_world)
if(TARGET test_sim_render)  # not in flight-only cross builds, which have no simulator
  target_compile_definitions(test_sim_render PRIVATE SAFLIP_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
endif()
