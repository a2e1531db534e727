# saflip_drivers_ouster: Ouster LEGACY and RNG19_RFL8_SIG16_NIR16 lidar packets (both directions),
# IMU packets, and scan assembly. Pure: no sockets, no exceptions, no allocation after init. The
# metadata JSON is read by saflip_drivers_ouster_json at start-up.
saflip_add_library(NAME saflip_drivers_ouster REALTIME NO_RTTI
  SOURCES
    src/ouster_packet.cpp
    src/ouster_scan.cpp
  DEPENDS saflip_hal saflip_drivers_lidar_common)
