# saflip_drivers_lidar_udp: hal::LidarSource for real sensors, UDP receive (drivers/net) feeding the
# Velodyne and Ouster codecs and scan assembly. The firmware's LiDAR entry point.
saflip_add_library(NAME saflip_drivers_lidar_udp REALTIME
  SOURCES src/udp_lidar_source.cpp
  DEPENDS saflip_hal saflip_drivers_net saflip_drivers_velodyne saflip_drivers_ouster)
