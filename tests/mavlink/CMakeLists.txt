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
