# saflip-calib: the integrator's calibration tool (DESIGN 1, issue 12). One source per sub-command.
saflip_add_executable(NAME saflip_calib_cli OUTPUT_NAME saflip-calib
  SOURCES main.cpp cmd_intrinsics.cpp cmd_check.cpp cmd_lidar_camera.cpp image_list.cpp
  DEPENDS saflip_calib_intrinsics saflip_calib_lidar_camera saflip_camera saflip_sim_io yaml-cpp CLI11::CLI11)
set_target_properties(saflip_calib_cli PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
