# LiDAR tests: codecs, scan assembly, capture readers, UDP receive; golden tests on the real
# captures in ../shared/data/lidar.
saflip_add_test(NAME test_lidar_golden
  SOURCES test_velodyne_golden.cpp test_ouster_golden.cpp
  LIBS saflip_drivers_velodyne saflip_drivers_ouster saflip_drivers_ouster_json saflip_drivers_pcap
  LABELS golden)

saflip_add_test(NAME test_velodyne_codec
  SOURCES test_velodyne_codec.cpp
  LIBS saflip_drivers_velodyne saflip_test_support)

saflip_add_test(NAME test_ouster_codec
  SOURCES test_ouster_codec.cpp
  LIBS saflip_drivers_ouster saflip_drivers_ouster_json saflip_test_support)

# Point geometry over random sensors and packets against the formulas written out in the test.
saflip_add_test(NAME test_lidar_geometry_properties
  SOURCES test_lidar_geometry_properties.cpp
  LIBS saflip_drivers_velodyne saflip_drivers_ouster
  LABELS "unit;property")

saflip_add_test(NAME test_pcap_reader
  SOURCES test_pcap_reader.cpp
  LIBS saflip_drivers_pcap saflip_test_support)

# Label needs_host_kernel: real UDP sockets with SO_TIMESTAMPNS / SO_RXQ_OVFL, which qemu-user
# does not emulate ("Protocol not available"), so the aarch64 run under the emulator leaves them out.
saflip_add_test(NAME test_udp_receiver
  SOURCES test_udp_receiver.cpp
  LIBS saflip_drivers_net saflip_test_support
  LABELS "unit;needs_host_kernel")

# The host tool end to end: runs the saflip binary on the real captures (not in a flight-only
# build, which has no host tools).
if(TARGET saflip_cli)
  find_package(nlohmann_json 3 REQUIRED)
  saflip_add_test(NAME test_lidar_cli
    SOURCES test_lidar_cli.cpp
    LIBS nlohmann_json::nlohmann_json
    LABELS golden)
  target_compile_definitions(test_lidar_cli PRIVATE SAFLIP_CLI="$<TARGET_FILE:saflip_cli>")
  add_dependencies(test_lidar_cli saflip_cli)
endif()

# The firmware's LiDAR path end to end: drivers/lidar_source's sources over a real UdpReceiver.
saflip_add_test(NAME test_udp_lidar_source
  SOURCES test_udp_lidar_source.cpp
  LIBS saflip_drivers_lidar_source saflip_drivers_net saflip_test_support
  LABELS "unit;needs_host_kernel")
