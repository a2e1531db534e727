# saflip_camera: the camera models (pinhole radial-tangential, fisheye equidistant), their inverse,
# both field-of-view definitions, the camera-file (ROS camera_info + saflip section) reader and the
# extrinsics-file reader (saflip-calib lidar-camera's T_camera_lidar, T_base_lidar).
# Eigen and yaml-cpp only, so the firmware and the simulator can read what saflip-calib writes; in
# rt_loop because saflip-fw reads these files at start-up and must not link calib/ (DESIGN 2). Not
# REALTIME: yaml-cpp throws, and the files are read once before the loop starts.
saflip_add_library(NAME saflip_camera
  SOURCES
    src/camera_model.cpp
    src/camera_file.cpp
    src/extrinsics_file.cpp
    src/yaml_file.cpp
  DEPENDS saflip_config yaml-cpp Eigen3::Eigen)
