# saflip_drivers_velodyne: VLP-16 / Puck LITE / VLP-16 Hi-Res codec (data and position packets,
# both directions) and scan assembly. Pure: no sockets, no exceptions, no allocation after init.
saflip_add_library(NAME saflip_drivers_velodyne REALTIME NO_RTTI
  SOURCES
    src/velodyne_packet.cpp
    src/velodyne_position.cpp
    src/velodyne_scan.cpp
    src/velodyne_encoder.cpp
  DEPENDS saflip_hal saflip_drivers_lidar_common)
