# saflip_sim_calib_data: calibration data with known truth (issue 12) - chessboards rendered
# through the camera model saflip-calib fits, and (saflip sim calib-data) the same board ray-cast
# by the simulated VLP-16.
saflip_add_library(NAME saflip_sim_calib_data
  SOURCES
    src/board_image.cpp
    src/calib_pairs.cpp
  DEPENDS saflip_camera Eigen3::Eigen
  PRIVATE_DEPENDS saflip_sim_common saflip_sim_world saflip_drivers_velodyne)
