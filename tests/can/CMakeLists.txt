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
saflip_add_test(NAME test_socketcan_frames SOURCES test_socketcan_frames.cpp LIBS saflip_drivers_socketcan)

# The `saflip can` command line: bad input exits 2 with a message naming the flag or file.
if(TARGET saflip_cli)
  add_test(NAME saflip_can_cli_exit_codes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_exit_codes.sh $<TARGET_FILE:saflip_cli>)
  set_tests_properties(saflip_can_cli_exit_codes PROPERTIES LABELS unit TIMEOUT 60)
endif()
