# saflip_drivers_can_imu: hal::ImuSource backed by DroneCAN RawIMU. Separate from the codec because
# the codec is a pure REALTIME (no-RTTI) target, while an implementation of a hal interface needs
# its type information where RTTI code (tests, tools, UBSan's vptr check) uses it. It never throws.
saflip_add_library(NAME saflip_drivers_can_imu
  SOURCES src/dronecan_imu_source.cpp
  DEPENDS saflip_drivers_dronecan saflip_hal saflip_core)
