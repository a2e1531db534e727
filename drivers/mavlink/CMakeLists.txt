# saflip_drivers_mavlink: the MAVLink 2 codec (notes/mavlink.md): framing, CRC-16/MCRF4XX with
# CRC_EXTRA, payload truncation and zero-fill, signing (SHA-256), a streaming parser with drops by
# reason and sequence gaps per peer, and the dozen messages saflip speaks. Pure: no sockets, no
# exceptions, no allocation; the transports and the autopilot driver are in ../mavlink_link.
saflip_add_library(NAME saflip_drivers_mavlink REALTIME
  SOURCES
    src/crc.cpp
    src/sha256.cpp
    src/messages.cpp
    src/frame_writer.cpp
    src/parser.cpp
  DEPENDS saflip_hal)
