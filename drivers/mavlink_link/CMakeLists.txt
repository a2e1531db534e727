# saflip_drivers_mavlink_link: the autopilot link (DESIGN 5, 6): UDP and serial transports behind
# one interface, and MavlinkAutopilot, which implements hal::PoseSource, ReferenceSink,
# AutopilotLink, CameraTrigger and OperatorText over the pure codec in ../mavlink.
# REALTIME (no exceptions) but with RTTI: it implements polymorphic hal interfaces whose type
# information RTTI users (tools, tests, UBSan's vptr check) need, as drivers/net does. open() is
# start-up, everything else is the real-time path and allocates nothing.
saflip_add_library(NAME saflip_drivers_mavlink_link REALTIME
  SOURCES
    src/udp_transport.cpp
    src/serial_transport.cpp
    src/mavlink_autopilot.cpp
  DEPENDS saflip_drivers_mavlink saflip_drivers_net saflip_hal saflip_core)
