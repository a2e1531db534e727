# Planner tests (DESIGN 4): view-pose step, horizon, surface of interest, mission, safety, and the
# whole cycle under the allocation guard.
saflip_add_library(NAME saflip_planner_test_scene SOURCES scene.cpp DEPENDS saflip_core)

saflip_add_test(NAME test_planner_view_step SOURCES test_view_step.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_horizon SOURCES test_horizon.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_surface_filter SOURCES test_surface_filter.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_safety SOURCES test_safety.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_mission SOURCES test_mission.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_alloc SOURCES test_planner_alloc.cpp LIBS saflip_core saflip_test_support)
saflip_add_library(NAME saflip_planner_test_clouds SOURCES cloud_files.cpp DEPENDS Eigen3::Eigen)
saflip_add_test(NAME test_point_cloud_io SOURCES test_point_cloud_io.cpp LIBS saflip_sim_io saflip_planner_test_clouds)
# Runs the real `saflip` binary.
find_package(nlohmann_json 3 REQUIRED)
saflip_add_test(NAME test_plan_cli SOURCES test_plan_cli.cpp LIBS saflip_planner_test_clouds nlohmann_json::nlohmann_json)
target_compile_definitions(test_plan_cli PRIVATE SAFLIP_CLI="$<TARGET_FILE:saflip_cli>")
add_dependencies(test_plan_cli saflip_cli)
