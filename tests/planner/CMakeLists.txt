# Planner tests (DESIGN 4): view-pose step, horizon, surface of interest, mission, safety, and the
# whole cycle under the allocation guard.
saflip_add_library(NAME saflip_planner_test_scene SOURCES scene.cpp DEPENDS saflip_core)

saflip_add_test(NAME test_planner_view_step SOURCES test_view_step.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_sign_hysteresis SOURCES test_sign_hysteresis.cpp LIBS saflip_core)
saflip_add_test(NAME test_planner_rough_face SOURCES test_rough_face.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_horizon SOURCES test_horizon.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_surface_filter SOURCES test_surface_filter.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_cut_clearance SOURCES test_cut_clearance.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_safety SOURCES test_safety.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_mission SOURCES test_mission.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_non_finite SOURCES test_non_finite.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_paper_rule SOURCES test_paper_rule.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_transit SOURCES test_transit.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_alloc SOURCES test_planner_alloc.cpp LIBS saflip_core saflip_test_support
                saflip_planner_test_scene)
saflip_add_library(NAME saflip_planner_test_clouds SOURCES cloud_files.cpp DEPENDS Eigen3::Eigen)
saflip_add_test(NAME test_point_cloud_io SOURCES test_point_cloud_io.cpp LIBS saflip_sim_io saflip_planner_test_clouds)
# Runs the real `saflip` binary (a host tool: not in a flight-only build).
if(TARGET saflip_cli)
  find_package(nlohmann_json 3 REQUIRED)
  saflip_add_test(NAME test_plan_cli SOURCES test_plan_cli.cpp LIBS saflip_planner_test_clouds nlohmann_json::nlohmann_json)
  target_compile_definitions(test_plan_cli PRIVATE SAFLIP_CLI="$<TARGET_FILE:saflip_cli>")
  add_dependencies(test_plan_cli saflip_cli)
endif()

# libFuzzer target for the cloud readers (ci preset): their sources are compiled into the fuzzer so
# that they carry coverage instrumentation; 20 s per CI run from the committed seeds.
if(SAFLIP_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  get_target_property(cloud_io_sources saflip_sim_io SOURCES)
  get_target_property(cloud_io_dir saflip_sim_io SOURCE_DIR)
  list(TRANSFORM cloud_io_sources PREPEND ${cloud_io_dir}/)
  add_executable(fuzz_point_cloud fuzz_point_cloud.cpp ${cloud_io_sources})
  target_include_directories(fuzz_point_cloud PRIVATE ${cloud_io_dir}/include)
  target_link_libraries(fuzz_point_cloud PRIVATE Eigen3::Eigen)
  saflip_target_defaults(fuzz_point_cloud)
  target_compile_options(fuzz_point_cloud PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_point_cloud PRIVATE -fsanitize=fuzzer)
  set(cloud_fuzz_work ${CMAKE_CURRENT_BINARY_DIR}/corpus_point_cloud)
  file(MAKE_DIRECTORY ${cloud_fuzz_work})
  add_test(NAME fuzz_point_cloud COMMAND fuzz_point_cloud -max_total_time=20 -timeout=10 -rss_limit_mb=2048
                                         -print_final_stats=1 ${cloud_fuzz_work} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_corpus)
  set_tests_properties(fuzz_point_cloud PROPERTIES LABELS fuzz TIMEOUT 90)
endif()
# DESIGN 4.1-4.2 over random parameters, faces and poses against a reference written in the test.
saflip_add_test(NAME test_planner_view_step_properties SOURCES test_view_step_properties.cpp
                LIBS saflip_planner_test_scene LABELS "unit;property")
