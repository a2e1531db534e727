# saflip_drivers_lidar_udp: hal::LidarSource for real sensors, UDP receive (drivers/net) feeding the
# Velodyne and Ouster codecs and scan assembly. The firmware's LiDAR entry point.
# Not REALTIME although poll() runs on the real-time thread (it neither throws nor allocates): its
# classes are polymorphic, and users built with RTTI (UBSan's vptr check in the ci preset) need
# the typeinfo that -fno-rtti would leave out of this library.
saflip_add_library(NAME saflip_drivers_lidar_udp
  SOURCES src/udp_lidar_source.cpp
  DEPENDS saflip_hal saflip_drivers_net saflip_drivers_velodyne saflip_drivers_ouster)
