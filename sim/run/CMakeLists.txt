# saflip_sim_run: `saflip sim run` - the simulated devices (VLP-16 packets from ray casts, a
# DroneCAN IMU node), the in-memory links the firmware's own drivers read them through, the
# mission file loader, and the runner: the wiring (sim_rig), the simulated clock that steps the
# world when the shared executive sleeps (sim_clock), the recorder, and scoring + report
# (mission_outcome).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/../missions/demo_pit.yaml SAFLIP_DEMO_YAML)
configure_file(src/demo_mission.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/demo_mission.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/../missions/demo_pit.yaml)

saflip_add_library(NAME saflip_sim_run
  SOURCES
    src/memory_links.cpp
    src/sim_lidar.cpp
    src/sim_imu.cpp
    src/sim_mission.cpp
    src/sim_rig.cpp
    src/sim_clock.cpp
    src/flight_recorder.cpp
    src/mission_outcome.cpp
    src/sim_runner.cpp
    src/capture_images.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/demo_mission.cpp
  DEPENDS saflip_sim_world saflip_sim_vehicle saflip_sim_scoring saflip_rt_log saflip_sim_report saflip_sim_render
          saflip_config saflip_rt_cycle saflip_rt_executive saflip_drivers_lidar_source saflip_drivers_velodyne
          saflip_drivers_dronecan saflip_drivers_can_imu saflip_sim_devices
  PRIVATE_DEPENDS saflip_camera)
