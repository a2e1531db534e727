# saflip_fw_config: saflip-fw's configuration file (DESIGN 8): devices, link, loop, calibration and
# the mission, validated before flight with file:line: key messages. Not REALTIME: yaml-cpp throws,
# and loading happens once before the loop starts.
saflip_add_library(NAME saflip_fw_config
  SOURCES src/fw_config.cpp
  DEPENDS saflip_config saflip_camera saflip_drivers_ouster_json saflip_drivers_velodyne)
