# The flight log (rt_loop/log): the MCAP writer's structure and the Foxglove JSON, then the files
# read back by the official reader, @mcap/core on Node.js, closed normally and cut by SIGKILL.
saflip_add_test(NAME test_mcap_writer SOURCES test_mcap_writer.cpp LIBS saflip_rt_log)

# The fixture installs @mcap/core from the npm registry into the build tree at test time (pinned
# by package-lock.json), so a fresh machine needs only node and npm (toolchain/install-deps.sh).
find_package(nlohmann_json 3 REQUIRED)
find_program(SAFLIP_NODE_EXECUTABLE node)
find_program(SAFLIP_NPM_EXECUTABLE npm)
if(SAFLIP_NODE_EXECUTABLE AND SAFLIP_NPM_EXECUTABLE)
  set(mcap_reader_dir ${CMAKE_CURRENT_BINARY_DIR}/mcap_reader)
  configure_file(mcap_reader/package.json ${mcap_reader_dir}/package.json COPYONLY)
  configure_file(mcap_reader/package-lock.json ${mcap_reader_dir}/package-lock.json COPYONLY)
  add_test(NAME log.InstallOfficialMcapReader
           COMMAND ${SAFLIP_NPM_EXECUTABLE} ci --prefix ${mcap_reader_dir} --no-audit --no-fund --loglevel=error)
  set_tests_properties(log.InstallOfficialMcapReader PROPERTIES FIXTURES_SETUP mcap_reader LABELS unit TIMEOUT 600)

  saflip_add_executable(NAME test_log_readback SOURCES test_log_readback.cpp
    DEPENDS saflip_rt_log GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_log_readback PRIVATE
    SAFLIP_NODE_EXECUTABLE="${SAFLIP_NODE_EXECUTABLE}"
    SAFLIP_MCAP_READER_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/mcap_reader/read_mcap.cjs"
    SAFLIP_MCAP_NODE_MODULES="${mcap_reader_dir}/node_modules")
  add_test(NAME log.McapReadBackWithOfficialReader COMMAND test_log_readback)
  set_tests_properties(log.McapReadBackWithOfficialReader PROPERTIES
    FIXTURES_REQUIRED mcap_reader LABELS unit TIMEOUT 120)

  # SIGKILL: a writer process killed mid-log, its file read by the stream reader.
  saflip_add_executable(NAME mcap_kill_writer SOURCES mcap_kill_writer.cpp DEPENDS saflip_rt_log)
  saflip_add_executable(NAME test_log_sigkill SOURCES test_log_sigkill.cpp
    DEPENDS nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  add_dependencies(test_log_sigkill mcap_kill_writer)
  target_compile_definitions(test_log_sigkill PRIVATE
    SAFLIP_NODE_EXECUTABLE="${SAFLIP_NODE_EXECUTABLE}"
    SAFLIP_MCAP_STREAM_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/mcap_reader/read_stream.cjs"
    SAFLIP_MCAP_NODE_MODULES="${mcap_reader_dir}/node_modules"
    SAFLIP_MCAP_KILL_WRITER="$<TARGET_FILE:mcap_kill_writer>")
  add_test(NAME log.McapCutBySigkillReadsEveryCompleteChunk COMMAND test_log_sigkill)
  set_tests_properties(log.McapCutBySigkillReadsEveryCompleteChunk PROPERTIES
    FIXTURES_REQUIRED mcap_reader LABELS unit TIMEOUT 120)
  # It starts a target binary as a child process: under qemu-user that needs the aarch64 binfmt_misc
  # handler, which build machines and CI containers usually lack (the child fails with ENOEXEC).
  # Label `exec_target`; the aarch64 test preset leaves it out.
  if(CMAKE_CROSSCOMPILING)
    set_tests_properties(log.McapCutBySigkillReadsEveryCompleteChunk PROPERTIES LABELS "unit;exec_target")
  endif()
else()
  message(WARNING "node or npm not found: the MCAP read-back tests are not built (toolchain/install-deps.sh installs them)")
endif()
