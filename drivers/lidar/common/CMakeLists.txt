# saflip_drivers_lidar_common: byte-order helpers for the pure LiDAR codecs (header-only).
saflip_add_library(NAME saflip_drivers_lidar_common INTERFACE)
