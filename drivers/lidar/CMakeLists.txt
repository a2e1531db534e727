# LiDAR drivers (DESIGN 5): pure codecs and scan assembly per sensor family, each its own target.
#   common/      little-endian byte helpers shared by the codecs (header-only)
#   velodyne/    saflip_drivers_velodyne: VLP-16 / Puck LITE / Hi-Res data and position packets
#   ouster/      saflip_drivers_ouster: LEGACY and RNG19_RFL8_SIG16_NIR16 lidar packets, IMU packets
#   ouster_json/ saflip_drivers_ouster_json: metadata JSON -> ouster::SensorInfo (start-up only)
saflip_add_subdirectories()
