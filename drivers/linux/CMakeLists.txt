# saflip_drivers_linux: what every Linux driver needs once (PX4's src/lib for the same reason):
# the MonotonicClock that paces the firmware (hal::Clock over clock_nanosleep(CLOCK_MONOTONIC,
# TIMER_ABSTIME)), timespec <-> ns, the mapping of kernel receive timestamps (SO_TIMESTAMPNS,
# CLOCK_REALTIME) onto CLOCK_MONOTONIC, the receive control messages (timestamp, overflow count)
# and a file-descriptor owner. Used by drivers/net and drivers/can/socketcan.
saflip_add_library(NAME saflip_drivers_linux REALTIME
  SOURCES
    src/time.cpp
    src/monotonic_clock.cpp
    src/unique_fd.cpp
    src/receive_ancillary.cpp
  DEPENDS saflip_hal)
