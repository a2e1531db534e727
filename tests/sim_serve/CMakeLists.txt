# sim serve (issue 11): its simulated autopilot at the link, through the firmware's MAVLink codec.
# The whole of `saflip sim serve` against the real saflip-fw is flown in tests/hil (label hil).
saflip_add_test(NAME test_sim_autopilot SOURCES test_sim_autopilot.cpp LIBS saflip_sim_serve)
add_test(NAME sim_serve.cli_bad_input
         COMMAND ${CMAKE_COMMAND} -DSAFLIP=$<TARGET_FILE:saflip_cli> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/bad_input
                 -DMISSION=${PROJECT_SOURCE_DIR}/tests/hil/missions/plane_wall_short.yaml
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.cmake)
set_tests_properties(sim_serve.cli_bad_input PROPERTIES LABELS unit)
