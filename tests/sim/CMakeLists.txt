# Simulator libraries (DESIGN 7): world, vehicle, scoring, log, report.
saflip_add_test(NAME test_sim_world
  SOURCES test_world_scenes.cpp test_world_queries.cpp test_world_mesh_io.cpp
  LIBS saflip_sim_world saflip_sim_common saflip_test_support)
saflip_add_test(NAME test_sim_scoring
  SOURCES test_scoring_geometry.cpp test_scoring_metrics.cpp
  LIBS saflip_sim_scoring saflip_sim_world)
