# Host tools (DESIGN 2, 7): the `saflip` command. Heavier libraries are allowed here; the
# firmware never links this folder.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Simulator libraries (DESIGN 7), one target per sub-folder.
add_subdirectory(common)
add_subdirectory(devices)
add_subdirectory(io)
add_subdirectory(world)
add_subdirectory(scoring)
add_subdirectory(vehicle)
add_subdirectory(report)
add_subdirectory(render)
add_subdirectory(reconstruct)
add_subdirectory(run)
add_subdirectory(serve)
add_subdirectory(batch)
add_subdirectory(calib_data)

# The host tool `saflip`. Each sub-command lives in its own tool/cmd_<name>.cpp and registers in
# tool/main.cpp; add its source and libraries below.
saflip_add_executable(NAME saflip_cli OUTPUT_NAME saflip
  SOURCES tool/main.cpp
  DEPENDS CLI11::CLI11)
set_target_properties(saflip_cli PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# saflip can (DroneCAN over SocketCAN): sim-imu, dump, send.
target_sources(saflip_cli PRIVATE tool/cmd_can.cpp tool/cmd_can_dump.cpp tool/cmd_can_send.cpp
                                  tool/cmd_can_sim_imu.cpp tool/cmd_can_profile.cpp)
target_link_libraries(saflip_cli PRIVATE saflip_drivers_socketcan saflip_drivers_dronecan saflip_sim_devices
                                         nlohmann_json::nlohmann_json)
# saflip mavlink dump: the autopilot link through the firmware's MAVLink 2 codec.
target_sources(saflip_cli PRIVATE tool/cmd_mavlink.cpp)
target_link_libraries(saflip_cli PRIVATE saflip_drivers_mavlink saflip_drivers_net nlohmann_json::nlohmann_json)
# saflip lidar (decode|stats): captures through the firmware's LiDAR decoders.
target_sources(saflip_cli PRIVATE tool/cmd_lidar.cpp tool/lidar_capture.cpp)
target_link_libraries(saflip_cli PRIVATE saflip_drivers_velodyne saflip_drivers_ouster saflip_drivers_ouster_json
                                         saflip_drivers_pcap nlohmann_json::nlohmann_json)
# saflip plan: offline what-if planning on a recorded cloud (planner core, YAML parameters, cloud readers).
target_sources(saflip_cli PRIVATE tool/cmd_plan.cpp tool/plan_offline.cpp)
target_link_libraries(saflip_cli PRIVATE saflip_core saflip_config saflip_sim_io nlohmann_json::nlohmann_json)
# saflip sim run: the main job - fly, score and report a simulated mission.
target_sources(saflip_cli PRIVATE tool/cmd_sim.cpp)
target_link_libraries(saflip_cli PRIVATE saflip_sim_run saflip_sim_batch)
# saflip sim serve: the simulated devices on real sockets for saflip-fw (HIL, issue 11).
target_sources(saflip_cli PRIVATE tool/cmd_sim_serve.cpp)
target_link_libraries(saflip_cli PRIVATE saflip_sim_serve saflip_fw_config)
# saflip sim reconstruct: COLMAP on the rendered captures, scored against the true surface.
target_sources(saflip_cli PRIVATE tool/cmd_sim_reconstruct.cpp)
target_link_libraries(saflip_cli PRIVATE saflip_sim_reconstruct)
# saflip sim calib-data: camera-LiDAR calibration pairs with known truth (saflip-calib lidar-camera).
target_sources(saflip_cli PRIVATE tool/cmd_sim_calib_data.cpp)
target_link_libraries(saflip_cli PRIVATE saflip_sim_calib_data)
