# saflip_drivers_socketcan: hal::CanBus on Linux raw CAN sockets (notes/can-dronecan.md section 3).
# REALTIME (no exceptions), with RTTI: it implements hal::CanBus, whose type information RTTI users
# (tools, tests) need.
saflip_add_library(NAME saflip_drivers_socketcan REALTIME
  SOURCES
    src/socketcan.cpp
    src/frame_codec.cpp
  DEPENDS saflip_hal saflip_drivers_linux)
