# saflip_drivers_socketcan: hal::CanBus on Linux raw CAN sockets (notes/can-dronecan.md section 3).
# Not a REALTIME (no-RTTI) target: it implements hal::CanBus, whose type information RTTI users
# (tools, tests, UBSan) need. It never throws.
saflip_add_library(NAME saflip_drivers_socketcan
  SOURCES
    src/socketcan.cpp
    src/frame_codec.cpp
  DEPENDS saflip_hal saflip_drivers_linux)
