# saflip_drivers_net: Linux UDP sockets for sensor streams (recvmmsg batches, kernel timestamps,
# large receive buffers, source filter, multicast) and a sender for simulated devices. Socket
# setup happens at start-up; receive() is the real-time path.
saflip_add_library(NAME saflip_drivers_net REALTIME
  SOURCES src/udp_receiver.cpp)
