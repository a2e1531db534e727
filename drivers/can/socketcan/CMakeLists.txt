# saflip_drivers_socketcan: hal::CanBus on Linux raw CAN sockets (notes/can-dronecan.md section 3).
# Compiled without exceptions: it sits on the real-time path.
saflip_add_library(NAME saflip_drivers_socketcan REALTIME
  SOURCES
    src/socketcan.cpp
    src/frame_codec.cpp
  DEPENDS saflip_hal)
