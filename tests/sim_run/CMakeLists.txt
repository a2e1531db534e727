# The main job end to end (issue 6): each shipped scenario flies in the simulator through the
# firmware's own drivers and cycle, and its ground-truth metrics must meet the bar. Also the
# mission loader's refusals and the CLI's exit codes.
saflip_add_test(NAME test_sim_scenarios SOURCES test_sim_scenarios.cpp LIBS saflip_sim_run LABELS "sim" TIMEOUT 900)
# saflip sim batch: spec, shards, a two-run batch and its merge (about 20 s).
saflip_add_test(NAME test_sim_batch SOURCES test_sim_batch.cpp LIBS saflip_sim_batch LABELS "sim" TIMEOUT 300)
saflip_add_test(NAME test_sim_mission_file SOURCES test_sim_mission_file.cpp LIBS saflip_sim_run)
saflip_add_test(NAME test_sim_devices SOURCES test_sim_devices.cpp LIBS saflip_sim_run saflip_test_support)
add_test(NAME sim_cli.BadMissionFileExitsTwo
         COMMAND ${CMAKE_COMMAND} -DSAFLIP=$<TARGET_FILE:saflip_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_mission.cmake)
set_tests_properties(sim_cli.BadMissionFileExitsTwo PROPERTIES LABELS unit TIMEOUT 60)
saflip_add_test(NAME test_sim_deskew SOURCES test_sim_deskew.cpp LIBS saflip_sim_run)
