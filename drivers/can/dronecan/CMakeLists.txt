# saflip_drivers_dronecan: DroneCAN (UAVCAN v0) codec and reassembly, NodeStatus publishing.
# Pure: no sockets, no exceptions, no allocation on receive (notes/can-dronecan.md).
saflip_add_library(NAME saflip_drivers_dronecan REALTIME NO_RTTI
  SOURCES
    src/crc.cpp
    src/float16.cpp
    src/bit_codec.cpp
    src/transport.cpp
    src/reassembler.cpp
    src/messages.cpp
    src/node_status_publisher.cpp
  DEPENDS saflip_hal saflip_core)
