# saflip_camera: the camera models (pinhole radial-tangential, fisheye equidistant), their inverse,
# both field-of-view definitions and the camera-file (ROS camera_info + saflip section) reader.
# Eigen and yaml-cpp only, so the firmware and the simulator can read what saflip-calib writes.
saflip_add_library(NAME saflip_camera
  SOURCES
    src/camera_model.cpp
    src/camera_file.cpp
  DEPENDS saflip_config yaml-cpp Eigen3::Eigen)
