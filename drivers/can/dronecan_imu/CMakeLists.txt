# saflip_drivers_can_imu: hal::ImuSource backed by DroneCAN RawIMU. REALTIME (no exceptions) but
# with RTTI, unlike the codec (NO_RTTI): an implementation of a hal interface needs its type
# information where RTTI code (tests, tools) derives from or casts to it.
saflip_add_library(NAME saflip_drivers_can_imu REALTIME
  SOURCES src/dronecan_imu_source.cpp
  DEPENDS saflip_drivers_dronecan saflip_hal saflip_core)
