# saflip_sim_devices: simulated devices that speak a real wire protocol over any hal transport, so
# the in-process simulator (sim/run, its in-memory links) and the host tool's stand-alone devices
# (`saflip can sim-imu` over SocketCAN) run one implementation. Host code; no allocation per frame.
saflip_add_library(NAME saflip_sim_devices
  SOURCES src/dronecan_imu_node.cpp
  DEPENDS saflip_drivers_dronecan saflip_hal saflip_core)
