# rt_loop/fw: saflip-fw, the firmware program (DESIGN 6, issue 10), and its configuration loader
# (config/). saflip-fw wires the Linux drivers, the MonotonicClock, the executive and the flight
# application; it must not link sim/ (checked below).
saflip_add_subdirectories()

find_package(CLI11 CONFIG REQUIRED)
saflip_add_executable(NAME saflip_fw OUTPUT_NAME saflip-fw
  SOURCES src/main.cpp src/firmware.cpp src/captures_csv.cpp
  DEPENDS saflip_fw_config saflip_rt_app saflip_rt_executive saflip_rt_log saflip_drivers_linux
          saflip_drivers_mavlink_link saflip_drivers_lidar_source saflip_drivers_net saflip_drivers_can_imu
          saflip_drivers_socketcan saflip_drivers_systemd saflip_version CLI11::CLI11)
