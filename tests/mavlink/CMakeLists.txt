# MAVLink 2 suite (notes/mavlink.md): the codec against node-mavlink's golden frames, its own unit
# tests (every drop reason), the transports and MavlinkAutopilot over real loopback UDP sockets
# and a pty, and the `saflip mavlink dump` command line.
find_package(nlohmann_json 3 REQUIRED)

saflip_add_test(NAME test_mavlink_golden SOURCES test_mavlink_golden.cpp golden_json.cpp
  LIBS saflip_drivers_mavlink nlohmann_json::nlohmann_json LABELS golden)
saflip_add_test(NAME test_mavlink_codec SOURCES test_mavlink_codec.cpp
  LIBS saflip_drivers_mavlink saflip_test_support)
saflip_add_test(NAME test_mavlink_link SOURCES test_mavlink_link.cpp
  LIBS saflip_drivers_mavlink_link saflip_test_support util)

# `saflip mavlink dump` end to end, and its bad flags.
if(TARGET saflip_cli)
  saflip_add_test(NAME test_mavlink_dump_cli SOURCES test_mavlink_dump_cli.cpp golden_json.cpp
    LIBS saflip_drivers_mavlink nlohmann_json::nlohmann_json)
  target_compile_definitions(test_mavlink_dump_cli PRIVATE SAFLIP_CLI="$<TARGET_FILE:saflip_cli>"
                                                           SAFLIP_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(test_mavlink_dump_cli saflip_cli)
  add_test(NAME saflip_mavlink_cli_exit_codes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_exit_codes.sh $<TARGET_FILE:saflip_cli>)
  set_tests_properties(saflip_mavlink_cli_exit_codes PROPERTIES LABELS unit TIMEOUT 60)
endif()
