# saflip_drivers_lidar_source: hal::LidarSource implementations that read packets from a
# hal::DatagramSource and assemble scans with the pure codecs (Velodyne, Ouster).
# REALTIME (no exceptions), with RTTI: the sources are polymorphic (hal::LidarSource), and a
# no-RTTI build would leave their typeinfo out for the RTTI code that uses them.
saflip_add_library(NAME saflip_drivers_lidar_source REALTIME
  SOURCES
    src/velodyne_source.cpp
    src/ouster_source.cpp
  DEPENDS saflip_hal saflip_drivers_velodyne saflip_drivers_ouster)
