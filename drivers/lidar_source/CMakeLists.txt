# saflip_drivers_lidar_source: hal::LidarSource implementations that read packets from a
# hal::DatagramSource and assemble scans with the pure codecs (Velodyne, Ouster).
# Not REALTIME: the sources are polymorphic (hal::LidarSource), and a no-RTTI build would leave
# their typeinfo out for users built with UBSan's vptr check. They still never throw.
saflip_add_library(NAME saflip_drivers_lidar_source
  SOURCES
    src/velodyne_source.cpp
    src/ouster_source.cpp
  DEPENDS saflip_hal saflip_drivers_velodyne saflip_drivers_ouster)
target_compile_options(saflip_drivers_lidar_source PRIVATE -fno-exceptions)
