# saflip_sim_serve: `saflip sim serve` - the simulator's world, vehicle and devices on real
# sockets (UDP LiDAR, SocketCAN IMU, a MAVLink 2 PX4 / ArduCopter autopilot with its camera) for
# the real saflip-fw process, scored with sim run's scoring (issue 11). Host code.
saflip_add_library(NAME saflip_sim_serve
  SOURCES src/sim_autopilot.cpp src/serve_runner.cpp src/fw_config_writer.cpp
  DEPENDS saflip_sim_run saflip_drivers_mavlink saflip_drivers_socketcan saflip_sim_vehicle saflip_rt_log)
