# HIL suite (DESIGN 10): real binaries against simulated devices on a real vcan. hil_run.sh gives
# every scenario a vcan interface - directly when the host kernel has vcan, otherwise inside
# Debian's User-Mode Linux with the host root as hostfs. Tests are labelled `hil`.
#
# AddressSanitizer cannot run inside UML: UML's guest address space ends near 0x7fc0000000, below
# the shadow range ASan maps at 0x7fff8000 ("Shadow memory range interleaves with an existing
# memory mapping. ASan cannot proceed correctly."). So when this build is sanitized, the binaries a
# scenario runs come from a nested build of the same sources without sanitizers, made as part of
# this build (ExternalProject), with the same compiler and warnings.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

set(SAFLIP_HIL_TARGETS saflip_cli saflip_fw hil_imu_probe hil_socketcan_probe)

if(SAFLIP_HIL_NESTED OR NOT SAFLIP_SANITIZE)
  saflip_add_executable(NAME hil_imu_probe SOURCES imu_probe.cpp
    DEPENDS saflip_drivers_socketcan saflip_drivers_can_imu CLI11::CLI11 nlohmann_json::nlohmann_json)
  saflip_add_executable(NAME hil_socketcan_probe SOURCES socketcan_probe.cpp
    DEPENDS saflip_drivers_socketcan saflip_test_support)
endif()
if(SAFLIP_HIL_NESTED)
  return()  # the nested build only provides binaries
endif()

if(SAFLIP_SANITIZE)
  include(ExternalProject)
  set(hil_bin ${CMAKE_CURRENT_BINARY_DIR}/nosan)
  ExternalProject_Add(saflip_hil_binaries
    SOURCE_DIR ${PROJECT_SOURCE_DIR}
    BINARY_DIR ${hil_bin}
    CMAKE_ARGS -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
               -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
               -DSAFLIP_SANITIZE=OFF -DSAFLIP_FUZZ=OFF -DSAFLIP_BUILD_BENCH=OFF -DSAFLIP_BUILD_TESTS=ON
               -DSAFLIP_WERROR=${SAFLIP_WERROR} -DSAFLIP_HIL_NESTED=ON -DSAFLIP_SHARED_DATA=${SAFLIP_SHARED_DATA}
    BUILD_COMMAND ${CMAKE_COMMAND} --build ${hil_bin} --target ${SAFLIP_HIL_TARGETS} -j 2
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON)
  set(SAFLIP_HIL_SAFLIP ${hil_bin}/bin/saflip)
  set(SAFLIP_HIL_IMU_PROBE ${hil_bin}/tests/hil/hil_imu_probe)
  set(SAFLIP_HIL_SOCKETCAN_PROBE ${hil_bin}/tests/hil/hil_socketcan_probe)
  set(SAFLIP_HIL_FW ${hil_bin}/rt_loop/fw/saflip-fw)
else()
  set(SAFLIP_HIL_SAFLIP $<TARGET_FILE:saflip_cli>)
  set(SAFLIP_HIL_IMU_PROBE $<TARGET_FILE:hil_imu_probe>)
  set(SAFLIP_HIL_SOCKETCAN_PROBE $<TARGET_FILE:hil_socketcan_probe>)
  set(SAFLIP_HIL_FW $<TARGET_FILE:saflip_fw>)
endif()

# Other suites that run the simulator for minutes (tests/recon) use the same unsanitized saflip.
set_property(GLOBAL PROPERTY SAFLIP_UNSANITIZED_CLI ${SAFLIP_HIL_SAFLIP})

set(SAFLIP_HIL_RUNNER ${CMAKE_CURRENT_SOURCE_DIR}/hil_run.sh)
# saflip_add_hil_test(NAME <test> SCENARIO <script> [ARGS ...] [MODULES ko ...] [TIMEOUT s]
#                     [EXPECT_EXIT code] [SERIAL] [LABELS extra ...])
# SERIAL: the scenario measures rates or latencies, so ctest runs it with nothing else beside it.
# Runs the scenario through hil_run.sh; EXPECT_EXIT turns a test of the runner itself around: it
# passes only when the runner exits with exactly that code.
function(saflip_add_hil_test)
  cmake_parse_arguments(ARG "SERIAL" "NAME;SCENARIO;TIMEOUT;EXPECT_EXIT" "ARGS;MODULES;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 50)
  endif()
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${ARG_NAME})
  set(mods)
  foreach(m ${ARG_MODULES})
    list(APPEND mods --module ${m})
  endforeach()
  set(cmd ${SAFLIP_HIL_RUNNER} --timeout ${ARG_TIMEOUT} --work ${work} ${mods} -- ${ARG_SCENARIO} ${ARG_ARGS})
  if(DEFINED ARG_EXPECT_EXIT)
    set(cmd ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.sh ${ARG_EXPECT_EXIT} ${cmd})
  endif()
  add_test(NAME ${ARG_NAME} COMMAND ${cmd})
  math(EXPR ctest_timeout "${ARG_TIMEOUT} + 15")
  set(labels hil ${ARG_LABELS})
  set_tests_properties(${ARG_NAME} PROPERTIES LABELS "${labels}" TIMEOUT ${ctest_timeout})
  if(ARG_SERIAL)
    set_tests_properties(${ARG_NAME} PROPERTIES RUN_SERIAL TRUE)
  endif()
endfunction()

set(s ${CMAKE_CURRENT_SOURCE_DIR}/scenarios)
# The runner itself: it must pass a good scenario and report a failing or hanging one.
saflip_add_hil_test(NAME hil_runner_passes_good_scenario SCENARIO ${s}/selftest_pass.sh ARGS "with space" "it's")
saflip_add_hil_test(NAME hil_runner_reports_failure SCENARIO ${s}/selftest_fail.sh EXPECT_EXIT 3)
saflip_add_hil_test(NAME hil_runner_reports_timeout SCENARIO ${s}/selftest_hang.sh TIMEOUT 12 EXPECT_EXIT 124)
# Scenario 1: simulated IMU -> saflip's IMU source; rate, values, drop, staleness.
saflip_add_hil_test(NAME hil_imu_sim_to_source SCENARIO ${s}/imu_sim_to_source.sh
  ARGS ${SAFLIP_HIL_SAFLIP} ${SAFLIP_HIL_IMU_PROBE} ${CMAKE_CURRENT_SOURCE_DIR}/imu_profile.csv SERIAL)
# Scenario 2: can-utils interoperation on golden.json.
saflip_add_hil_test(NAME hil_can_utils_interop SCENARIO ${s}/can_utils_interop.sh
  ARGS ${SAFLIP_HIL_SAFLIP} ${SAFLIP_SHARED_DATA}/dronecan/golden.json ${CMAKE_CURRENT_SOURCE_DIR}/golden_interop.py
  SERIAL)
# The SocketCAN driver itself: FD, timestamps, filters, kernel drops, error frames, ENOBUFS, reopen.
saflip_add_hil_test(NAME hil_socketcan_driver SCENARIO ${s}/socketcan_driver.sh ARGS ${SAFLIP_HIL_SOCKETCAN_PROBE}
  MODULES net/sched/sch_plug.ko SERIAL)
# Whole missions (issue 11): the real saflip-fw against `saflip sim serve` (simulated VLP-16 over
# UDP, the DroneCAN IMU on the vcan, PX4 or ArduPilot at the MAVLink link, the camera), scored from
# ground truth. Real time (saflip-fw paces itself on CLOCK_MONOTONIC): a trimmed plane_wall, about
# 72 s of flight, 65-90 s per test; the set flies for about 15 minutes. Labels hil and
# hil_mission. They take about a third of one core (two processes inside one UML guest), so CI
# (.ci/run) flies them at normal priority beside the CPU-bound tests and cross builds, which it
# runs niced: the flights keep their pace and the build uses the cycles real time leaves idle.
# saflip_add_hil_mission(NAME <test> AUTOPILOT px4|ardupilot CASE <case> [MISSION name] [TIMEOUT s]
#                        [SERVE_ARGS ...]); MISSION defaults to plane_wall_short (missions/<name>.yaml).
function(saflip_add_hil_mission)
  cmake_parse_arguments(ARG "" "NAME;AUTOPILOT;CASE;MISSION;TIMEOUT" "SERVE_ARGS" ${ARGN})
  if(NOT ARG_MISSION)
    set(ARG_MISSION plane_wall_short)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  saflip_add_hil_test(NAME ${ARG_NAME} SCENARIO ${s}/fw_mission.sh
    ARGS ${SAFLIP_HIL_SAFLIP} ${SAFLIP_HIL_FW} ${CMAKE_CURRENT_SOURCE_DIR}/missions/${ARG_MISSION}.yaml
         ${ARG_AUTOPILOT} ${CMAKE_CURRENT_SOURCE_DIR}/mission_check.py ${ARG_CASE} ${ARG_SERVE_ARGS}
    TIMEOUT ${ARG_TIMEOUT} SERIAL LABELS hil_mission)
endfunction()
saflip_add_hil_mission(NAME hil_mission_plane_wall_px4 AUTOPILOT px4 CASE full)
saflip_add_hil_mission(NAME hil_mission_plane_wall_ardupilot AUTOPILOT ardupilot CASE full)
# Around a building's corner (126 s of flight): the longest.
saflip_add_hil_mission(NAME hil_mission_building_corner_px4 AUTOPILOT px4 CASE full MISSION building_corner_short
  TIMEOUT 200)
# Faults, each its own flight (times in seconds after the firmware got control; the first
# sweep runs from about 5 s to 20 s).
saflip_add_hil_mission(NAME hil_fault_lidar_drops AUTOPILOT px4 CASE lidar_faults
  SERVE_ARGS --lidar-drop 0.05 --lidar-duplicate 0.005 --lidar-reorder 0.005)
saflip_add_hil_mission(NAME hil_fault_imu_stop AUTOPILOT px4 CASE imu_stop SERVE_ARGS --imu-stop 10,2)
saflip_add_hil_mission(NAME hil_fault_offboard_pause AUTOPILOT px4 CASE offboard_pause SERVE_ARGS --offboard-pause 12,10)
saflip_add_hil_mission(NAME hil_fault_link_lost AUTOPILOT px4 CASE link_lost SERVE_ARGS --heartbeat-stop 12 --timeout 30)
saflip_add_hil_mission(NAME hil_fault_flood AUTOPILOT px4 CASE flood)
# saflip-fw signalled mid-mission; its log read back by @mcap/core (tests/log's npm fixture).
find_program(SAFLIP_NODE_EXECUTABLE node)
find_program(SAFLIP_NPM_EXECUTABLE npm)
if(SAFLIP_NODE_EXECUTABLE AND SAFLIP_NPM_EXECUTABLE)
  set(mcap_reader_modules ${PROJECT_BINARY_DIR}/tests/log/mcap_reader/node_modules)
  foreach(sig sigterm sigkill)
    saflip_add_hil_mission(NAME hil_fault_${sig} AUTOPILOT px4 CASE ${sig}
      SERVE_ARGS ${SAFLIP_NODE_EXECUTABLE} ${mcap_reader_modules} ${PROJECT_SOURCE_DIR}/tests/log/mcap_reader
                 --timeout 40)
    set_tests_properties(hil_fault_${sig} PROPERTIES FIXTURES_REQUIRED mcap_reader)
  endforeach()
endif()
