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
  LIBS saflip_drivers_dronecan saflip_test_support)
saflip_add_test(NAME test_socketcan_frames SOURCES test_socketcan_frames.cpp LIBS saflip_drivers_socketcan)
