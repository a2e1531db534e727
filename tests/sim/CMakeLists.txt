# Simulator libraries (DESIGN 7): world, vehicle, scoring, log, report, and the scripted
# end-to-end flight. One executable, so a sanitizer build links once, not six times.
saflip_add_test(NAME test_sim
  SOURCES
    test_world_scenes.cpp test_world_queries.cpp test_world_mesh_io.cpp
    test_scoring_geometry.cpp test_scoring_metrics.cpp
    test_log.cpp
    test_vehicle.cpp
    test_report.cpp
    test_pipeline.cpp
  LIBS saflip_sim_report saflip_sim_log saflip_sim_vehicle saflip_sim_scoring saflip_sim_world saflip_sim_common
       saflip_test_support)
target_compile_definitions(test_sim PRIVATE SAFLIP_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")

# The MCAP read-back test runs the official reader, @mcap/core, on Node.js. The fixture installs
# it from the npm registry into the build tree at test time (pinned by package-lock.json), so a
# fresh machine needs only node and npm (toolchain/install-deps.sh).
find_program(SAFLIP_NODE_EXECUTABLE node)
find_program(SAFLIP_NPM_EXECUTABLE npm)
if(SAFLIP_NODE_EXECUTABLE AND SAFLIP_NPM_EXECUTABLE)
  set(mcap_reader_dir ${CMAKE_CURRENT_BINARY_DIR}/mcap_reader)
  configure_file(mcap_reader/package.json ${mcap_reader_dir}/package.json COPYONLY)
  configure_file(mcap_reader/package-lock.json ${mcap_reader_dir}/package-lock.json COPYONLY)
  add_test(NAME sim_log.InstallOfficialMcapReader
           COMMAND ${SAFLIP_NPM_EXECUTABLE} ci --prefix ${mcap_reader_dir} --no-audit --no-fund --loglevel=error)
  set_tests_properties(sim_log.InstallOfficialMcapReader PROPERTIES FIXTURES_SETUP mcap_reader LABELS unit TIMEOUT 600)
  saflip_add_executable(NAME test_sim_log_readback SOURCES test_log_readback.cpp
    DEPENDS saflip_sim_log GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_sim_log_readback PRIVATE
    SAFLIP_NODE_EXECUTABLE="${SAFLIP_NODE_EXECUTABLE}"
    SAFLIP_MCAP_READER_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/mcap_reader/read_mcap.cjs"
    SAFLIP_MCAP_NODE_MODULES="${mcap_reader_dir}/node_modules")
  add_test(NAME sim_log.McapReadBackWithOfficialReader COMMAND test_sim_log_readback)
  set_tests_properties(sim_log.McapReadBackWithOfficialReader PROPERTIES
    FIXTURES_REQUIRED mcap_reader LABELS unit TIMEOUT 120)
else()
  message(WARNING "node or npm not found: the MCAP read-back test is not built (toolchain/install-deps.sh installs them)")
endif()
saflip_add_test(NAME test_sim_vehicle SOURCES test_vehicle.cpp LIBS saflip_sim_vehicle)
saflip_add_test(NAME test_sim_report SOURCES test_report.cpp LIBS saflip_sim_report saflip_sim_world)
saflip_add_test(NAME test_sim_pipeline SOURCES test_pipeline.cpp
  LIBS saflip_sim_report saflip_sim_log saflip_sim_vehicle saflip_sim_scoring saflip_sim_world)
target_compile_definitions(test_sim_pipeline PRIVATE SAFLIP_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}")
