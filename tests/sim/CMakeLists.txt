# Simulator libraries (DESIGN 7): world, vehicle, scoring, report, and the scripted end-to-end
# flight (with rt_loop/log's flight log; its own tests are in tests/log). One executable, so a sanitizer build links once, not six times.
saflip_add_test(NAME test_sim
  SOURCES
    test_world_scenes.cpp test_world_queries.cpp test_world_mesh_io.cpp
    test_scoring_geometry.cpp test_scoring_metrics.cpp
    test_vehicle.cpp
    test_report.cpp
    test_pipeline.cpp
  LIBS saflip_sim_report saflip_rt_log saflip_sim_vehicle saflip_sim_scoring saflip_sim_world saflip_sim_common
       saflip_test_support)
target_compile_definitions(test_sim PRIVATE SAFLIP_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")

saflip_add_test(NAME test_sim_vehicle SOURCES test_vehicle.cpp LIBS saflip_sim_vehicle)
saflip_add_test(NAME test_sim_report SOURCES test_report.cpp LIBS saflip_sim_report saflip_sim_world)
saflip_add_test(NAME test_sim_pipeline SOURCES test_pipeline.cpp
  LIBS saflip_sim_report saflip_rt_log saflip_sim_vehicle saflip_sim_scoring saflip_sim_world)
target_compile_definitions(test_sim_pipeline PRIVATE SAFLIP_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
