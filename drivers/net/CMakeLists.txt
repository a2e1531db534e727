# saflip_drivers_net: Linux UDP sockets for sensor streams (recvmmsg batches, kernel timestamps,
# large receive buffers, source filter, multicast) and a sender for simulated devices. Socket
# setup happens at start-up; receive() is the real-time path (it neither throws nor allocates).
# REALTIME (no exceptions), with RTTI: UdpReceiver is a polymorphic hal::DatagramSource, and users
# built with RTTI need the typeinfo that -fno-rtti leaves out.
saflip_add_library(NAME saflip_drivers_net REALTIME
  SOURCES src/udp_receiver.cpp
  DEPENDS saflip_hal saflip_drivers_linux)
