# Planner tests (DESIGN 4): view-pose step, horizon, surface of interest, mission, safety, and the
# whole cycle under the allocation guard.
saflip_add_library(NAME saflip_planner_test_scene SOURCES scene.cpp DEPENDS saflip_core)

saflip_add_test(NAME test_planner_view_step SOURCES test_view_step.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_horizon SOURCES test_horizon.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_surface_filter SOURCES test_surface_filter.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_safety SOURCES test_safety.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_mission SOURCES test_mission.cpp LIBS saflip_planner_test_scene)
saflip_add_test(NAME test_planner_alloc SOURCES test_planner_alloc.cpp LIBS saflip_core saflip_test_support)
