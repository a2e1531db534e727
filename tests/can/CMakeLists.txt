# CAN suite: DroneCAN codec (unit + golden vectors from pydronecan), the DroneCAN IMU source and
# the SocketCAN driver's pure parts. Needs no CAN in the kernel; tests/hil covers the sockets.
find_package(nlohmann_json 3 REQUIRED)

saflip_add_test(NAME test_dronecan_golden SOURCES test_dronecan_golden.cpp golden_cases.cpp
  LIBS saflip_drivers_dronecan nlohmann_json::nlohmann_json LABELS golden)
saflip_add_test(NAME test_dronecan_codec SOURCES test_dronecan_codec.cpp
  LIBS saflip_drivers_dronecan saflip_test_support)
saflip_add_test(NAME test_dronecan_reassembler SOURCES test_dronecan_reassembler.cpp golden_cases.cpp
  LIBS saflip_drivers_dronecan saflip_test_support nlohmann_json::nlohmann_json)
saflip_add_test(NAME test_dronecan_imu_source SOURCES test_dronecan_imu_source.cpp
  LIBS saflip_drivers_can_imu saflip_test_support)
# float16 and DSDL bit packing over every half and random values against the rules.
saflip_add_test(NAME test_dronecan_properties SOURCES test_dronecan_properties.cpp
  LIBS saflip_drivers_dronecan LABELS "unit;property")
saflip_add_test(NAME test_socketcan_frames SOURCES test_socketcan_frames.cpp LIBS saflip_drivers_socketcan)

# The `saflip can` command line: bad input exits 2 with a message naming the flag or file.
if(TARGET saflip_cli)
  add_test(NAME saflip_can_cli_exit_codes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_exit_codes.sh $<TARGET_FILE:saflip_cli>)
  set_tests_properties(saflip_can_cli_exit_codes PROPERTIES LABELS unit TIMEOUT 60)
endif()

# libFuzzer target for the DroneCAN receive path (ci preset). The codec's sources are compiled
# into the fuzzer so that they carry libFuzzer's coverage instrumentation; 20 s per CI run.
if(SAFLIP_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  get_target_property(dronecan_sources saflip_drivers_dronecan SOURCES)
  get_target_property(dronecan_dir saflip_drivers_dronecan SOURCE_DIR)
  list(TRANSFORM dronecan_sources PREPEND ${dronecan_dir}/)
  add_executable(fuzz_dronecan fuzz_dronecan.cpp ${dronecan_sources})
  # Only the hal CAN header is needed: the codec calls nothing in saflip_core.
  target_include_directories(fuzz_dronecan PRIVATE ${dronecan_dir}/include
                                                   $<TARGET_PROPERTY:saflip_hal,INTERFACE_INCLUDE_DIRECTORIES>)
  saflip_target_defaults(fuzz_dronecan)
  target_compile_options(fuzz_dronecan PRIVATE -fsanitize=fuzzer -fno-exceptions -fno-rtti)
  target_link_options(fuzz_dronecan PRIVATE -fsanitize=fuzzer)
  set(fuzz_work ${CMAKE_CURRENT_BINARY_DIR}/corpus_dronecan)
  file(MAKE_DIRECTORY ${fuzz_work})
  add_test(NAME fuzz_dronecan COMMAND fuzz_dronecan -max_total_time=20 -timeout=10 -rss_limit_mb=2048
                                      -print_final_stats=1 ${fuzz_work})
  set_tests_properties(fuzz_dronecan PROPERTIES LABELS fuzz TIMEOUT 90)
endif()
