# saflip_calib_lidar_camera: the camera-LiDAR extrinsic from board poses - the board's plane in
# the camera (PnP on its corners), the board found in each scan (RANSAC planes of the board's
# size in a region), Ceres point-to-plane with a robust loss, jackknife standard deviations.
saflip_add_library(NAME saflip_calib_lidar_camera
  SOURCES
    src/board_plane.cpp
    src/extrinsic_solve.cpp
  DEPENDS saflip_calib_intrinsics saflip_camera Eigen3::Eigen
  PRIVATE_DEPENDS Ceres::ceres)
