# saflip-fw (issue 10): --check on the shipped example and on bad configurations, and its link
# closure. Each bad configuration in bad/ is one ctest: exit code 2 and a message naming the file,
# the line and the key (the key is in the file's first comment line).
set(fw_check ${CMAKE_CURRENT_SOURCE_DIR}/check_config.cmake)
# In a cross build saflip-fw runs on the target's ABI, through the toolchain's emulator (the
# bullseye loader, qemu-aarch64), like every other test there.
set(fw_cmd ${CMAKE_CROSSCOMPILING_EMULATOR} $<TARGET_FILE:saflip_fw>)

add_test(NAME fw.check.example
         COMMAND ${CMAKE_COMMAND} "-DSAFLIP_FW=${fw_cmd}" -DCONFIG=${PROJECT_SOURCE_DIR}/deploy/saflip.yaml
                 -DEXPECT_RC=0 -P ${fw_check})
add_test(NAME fw.check.example_with_sim_mission
         COMMAND ${CMAKE_COMMAND} "-DSAFLIP_FW=${fw_cmd}" -DCONFIG=${PROJECT_SOURCE_DIR}/deploy/saflip.yaml
                 "-DEXTRA=--mission;${PROJECT_SOURCE_DIR}/sim/missions/demo_pit.yaml" -DEXPECT_RC=0 -P ${fw_check})
# A mission whose route is a QGroundControl plan beside it (resolved from the mission's folder).
add_test(NAME fw.check.example_with_qgc_mission
         COMMAND ${CMAKE_COMMAND} "-DSAFLIP_FW=${fw_cmd}" -DCONFIG=${PROJECT_SOURCE_DIR}/deploy/saflip.yaml
                 "-DEXTRA=--mission;${PROJECT_SOURCE_DIR}/sim/missions/plane_wall_qgc.yaml"
                 "-DOUT_NEEDLE=plane_wall_qgc.yaml: 4 waypoints" -DEXPECT_RC=0 -P ${fw_check})
set_tests_properties(fw.check.example_with_qgc_mission PROPERTIES LABELS "fw;unit")
file(GLOB bad_configs ${CMAKE_CURRENT_SOURCE_DIR}/bad/*.yaml)
foreach(config ${bad_configs})
  get_filename_component(name ${config} NAME_WE)
  file(STRINGS ${config} first LIMIT_COUNT 1)
  if(NOT first MATCHES "naming key '([^']+)'")
    continue()  # a helper file (bad_mission.yaml), not a case
  endif()
  set(key ${CMAKE_MATCH_1})
  set(message_file ${name}.yaml)
  if(first MATCHES "in ([a-z_]+\\.yaml)")
    set(message_file ${CMAKE_MATCH_1})
  endif()
  add_test(NAME fw.check.bad.${name}
           COMMAND ${CMAKE_COMMAND} "-DSAFLIP_FW=${fw_cmd}" -DCONFIG=${config} -DEXPECT_RC=2
                   -DKEY=${key} -DMESSAGE_FILE=${message_file} -P ${fw_check})
  set_tests_properties(fw.check.bad.${name} PROPERTIES LABELS "fw;unit")
endforeach()
# saflip-calib's files instead of typed figures: the raw-image FOV of OpenCV's left camera (67.79 x
# 50.88 deg through its barrel distortion; 61.6 x 48.2 by the pinhole formula) and T_base_lidar.
add_test(NAME fw.check.calibration_files
         COMMAND ${CMAKE_COMMAND} "-DSAFLIP_FW=${fw_cmd}" -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/good/calib_files.yaml
                 "-DOUT_NEEDLE=camera FOV 67.79 x 50.88 deg; LiDAR in base_link at \\[0.050, 0.000, 0.150\\] m"
                 -DEXPECT_RC=0 -P ${fw_check})
set_tests_properties(fw.check.example fw.check.example_with_sim_mission fw.check.calibration_files
                     PROPERTIES LABELS "fw;unit")

# Flags and files that are not there: exit code 2 (a message naming the flag or the file).
add_test(NAME fw.check.bad_flag
         COMMAND ${CMAKE_COMMAND} "-DSAFLIP_FW=${fw_cmd}" -DCONFIG=${PROJECT_SOURCE_DIR}/deploy/saflip.yaml
                 -DEXTRA=--no-such-flag -DEXPECT_RC=2 -DNEEDLE=no-such-flag -P ${fw_check})
add_test(NAME fw.check.missing_config
         COMMAND ${CMAKE_COMMAND} "-DSAFLIP_FW=${fw_cmd}" -DCONFIG=${CMAKE_CURRENT_BINARY_DIR}/none.yaml
                 -DEXPECT_RC=2 -DNEEDLE=none.yaml -P ${fw_check})
add_test(NAME fw.check.missing_mission
         COMMAND ${CMAKE_COMMAND} "-DSAFLIP_FW=${fw_cmd}" -DCONFIG=${PROJECT_SOURCE_DIR}/deploy/saflip.yaml
                 "-DEXTRA=--mission;${CMAKE_CURRENT_BINARY_DIR}/no_mission.yaml" -DEXPECT_RC=2 -DNEEDLE=no_mission.yaml
                 -P ${fw_check})
set_tests_properties(fw.check.bad_flag fw.check.missing_config fw.check.missing_mission PROPERTIES LABELS "fw;unit")

# The link closure of saflip-fw (direct and interface dependencies, recursively).
function(saflip_link_closure target out)
  set(seen "")
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo t)
    if(t IN_LIST seen OR NOT TARGET ${t})
      continue()
    endif()
    get_target_property(aliased ${t} ALIASED_TARGET)
    if(aliased)
      set(t ${aliased})
    endif()
    list(APPEND seen ${t})
    get_target_property(type ${t} TYPE)
    set(deps "")
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(direct ${t} LINK_LIBRARIES)
      if(direct)
        list(APPEND deps ${direct})
      endif()
    endif()
    get_target_property(iface ${t} INTERFACE_LINK_LIBRARIES)
    if(iface)
      list(APPEND deps ${iface})
    endif()
    foreach(d ${deps})
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" d "${d}")
      list(APPEND todo ${d})
    endforeach()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()
saflip_link_closure(saflip_fw fw_closure)
add_test(NAME fw.no_sim_link COMMAND ${CMAKE_COMMAND} "-DLIBS=${fw_closure}" -P ${CMAKE_CURRENT_SOURCE_DIR}/no_sim_link.cmake)
set_tests_properties(fw.no_sim_link PROPERTIES LABELS "fw;unit")

# The end-to-end test's LiDAR: a VLP-16 on loopback seeing a wall from the fake autopilot's pose.
saflip_add_executable(NAME fw_lidar_feeder SOURCES fw_lidar_feeder.cpp DEPENDS saflip_drivers_velodyne)

# End to end (label fw, about 35 s each): node-mavlink plays PX4, then ArduPilot, against the real
# saflip-fw on loopback, fed by fw_lidar_feeder; imu: none (this host kernel has no vcan; the IMU
# over vcan is tested in tests/hil). The fixture installs node-mavlink from npm (pinned by
# package-lock.json) into the build tree.
find_program(SAFLIP_NODE_EXECUTABLE node)
find_program(SAFLIP_NPM_EXECUTABLE npm)
# Not in a cross build: the peer starts saflip-fw itself, without the toolchain's emulator.
if(SAFLIP_NODE_EXECUTABLE AND SAFLIP_NPM_EXECUTABLE AND NOT CMAKE_CROSSCOMPILING)
  set(fw_peer_dir ${CMAKE_CURRENT_BINARY_DIR}/peer)
  configure_file(peer/package.json ${fw_peer_dir}/package.json COPYONLY)
  configure_file(peer/package-lock.json ${fw_peer_dir}/package-lock.json COPYONLY)
  add_test(NAME fw.InstallNodeMavlink
           COMMAND ${SAFLIP_NPM_EXECUTABLE} ci --prefix ${fw_peer_dir} --no-audit --no-fund --loglevel=error)
  set_tests_properties(fw.InstallNodeMavlink PROPERTIES FIXTURES_SETUP fw_node_mavlink LABELS fw TIMEOUT 600)
  foreach(kind px4 ardupilot)
    add_test(NAME fw.e2e.${kind}
             COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${fw_peer_dir}/node_modules
                     ${SAFLIP_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/peer/fw_e2e.cjs --kind ${kind}
                     --fw $<TARGET_FILE:saflip_fw> --feeder $<TARGET_FILE:fw_lidar_feeder>
                     --work ${CMAKE_CURRENT_BINARY_DIR}/e2e_${kind})
    set_tests_properties(fw.e2e.${kind} PROPERTIES FIXTURES_REQUIRED fw_node_mavlink LABELS fw TIMEOUT 120
                         RESOURCE_LOCK fw_e2e)
  endforeach()
elseif(NOT CMAKE_CROSSCOMPILING)
  message(WARNING "node or npm not found: saflip-fw's end-to-end tests are not built (toolchain/install-deps.sh installs them)")
endif()

# The loop with the real UDP LiDAR and MAVLink drivers on loopback: no allocation, no page fault
# per cycle (about 7 s: it runs at the real 50 Hz).
saflip_add_test(NAME test_fw_alloc SOURCES test_fw_alloc.cpp
  LIBS saflip_rt_app saflip_drivers_mavlink_link saflip_drivers_lidar_source saflip_drivers_net saflip_drivers_linux
       saflip_drivers_velodyne saflip_test_support LABELS "fw;unit;needs_host_kernel")
target_include_directories(test_fw_alloc PRIVATE ${PROJECT_SOURCE_DIR}/rt_loop/fw/src ${PROJECT_SOURCE_DIR}/tests/mavlink)
