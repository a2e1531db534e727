# MAVLink 2 suite (notes/mavlink.md): the codec against node-mavlink's golden frames, its own unit
# tests (every drop reason), the transports and MavlinkAutopilot over real loopback UDP sockets
# and a pty, and the `saflip mavlink dump` command line.
find_package(nlohmann_json 3 REQUIRED)

saflip_add_test(NAME test_mavlink_golden SOURCES test_mavlink_golden.cpp golden_json.cpp
  LIBS saflip_drivers_mavlink nlohmann_json::nlohmann_json LABELS golden)
saflip_add_test(NAME test_mavlink_codec SOURCES test_mavlink_codec.cpp
  LIBS saflip_drivers_mavlink saflip_test_support)
# Label needs_host_kernel: real UDP sockets with SO_TIMESTAMPNS / SO_RXQ_OVFL, which qemu-user
# does not emulate ("Protocol not available"), and a pty's termios the same; so the aarch64 run under the emulator leaves them out.
saflip_add_test(NAME test_mavlink_link SOURCES test_mavlink_link.cpp
  LIBS saflip_drivers_mavlink_link saflip_test_support util LABELS "unit;needs_host_kernel")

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

# node-mavlink (npm), the independent peer: installed into the build tree at test time, pinned by
# peer/package-lock.json (fixture mavlink_peer), as tests/sim does for @mcap/core. Other suites
# (the firmware's end-to-end test) run peer/fake_autopilot.cjs with
# NODE_PATH=${PROJECT_BINARY_DIR}/tests/mavlink/peer/node_modules and FIXTURES_REQUIRED mavlink_peer.
find_program(SAFLIP_NODE_EXECUTABLE node)
find_program(SAFLIP_NPM_EXECUTABLE npm)
if(SAFLIP_NODE_EXECUTABLE AND SAFLIP_NPM_EXECUTABLE)
  set(peer_dir ${CMAKE_CURRENT_BINARY_DIR}/peer)
  configure_file(peer/package.json ${peer_dir}/package.json COPYONLY)
  configure_file(peer/package-lock.json ${peer_dir}/package-lock.json COPYONLY)
  add_test(NAME mavlink_peer.InstallNodeMavlink
           COMMAND ${SAFLIP_NPM_EXECUTABLE} ci --prefix ${peer_dir} --no-audit --no-fund --loglevel=error)
  set_tests_properties(mavlink_peer.InstallNodeMavlink PROPERTIES FIXTURES_SETUP mavlink_peer LABELS unit TIMEOUT 600)
  saflip_add_executable(NAME test_mavlink_interop SOURCES test_mavlink_interop.cpp golden_json.cpp
    DEPENDS saflip_drivers_mavlink nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_mavlink_interop PRIVATE
    SAFLIP_SHARED_DATA="${SAFLIP_SHARED_DATA}"
    SAFLIP_NODE_EXECUTABLE="${SAFLIP_NODE_EXECUTABLE}"
    SAFLIP_MAVLINK_PEER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/peer"
    SAFLIP_MAVLINK_NODE_MODULES="${peer_dir}/node_modules"
    SAFLIP_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_test(NAME mavlink_interop.NodeMavlinkBothWays COMMAND test_mavlink_interop)
  set_tests_properties(mavlink_interop.NodeMavlinkBothWays PROPERTIES FIXTURES_REQUIRED mavlink_peer LABELS "unit;needs_host_kernel" TIMEOUT 120)
  # The fake autopilot other suites use, against MavlinkAutopilot (about 10 s of flying).
  saflip_add_executable(NAME test_fake_autopilot SOURCES test_fake_autopilot.cpp
    DEPENDS saflip_drivers_mavlink_link nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_fake_autopilot PRIVATE
    SAFLIP_NODE_EXECUTABLE="${SAFLIP_NODE_EXECUTABLE}"
    SAFLIP_MAVLINK_PEER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/peer"
    SAFLIP_MAVLINK_NODE_MODULES="${peer_dir}/node_modules"
    SAFLIP_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  add_test(NAME mavlink_peer.FakeAutopilotPx4AndArduPilot COMMAND test_fake_autopilot)
  # It flies MavlinkAutopilot over the real UDP transport: needs_host_kernel, as test_mavlink_link.
  set_tests_properties(mavlink_peer.FakeAutopilotPx4AndArduPilot PROPERTIES FIXTURES_REQUIRED mavlink_peer
                       LABELS "unit;needs_host_kernel" TIMEOUT 120)
else()
  message(WARNING "node or npm not found: the node-mavlink interoperation test is not built (toolchain/install-deps.sh installs them)")
endif()
