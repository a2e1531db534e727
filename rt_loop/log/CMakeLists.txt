# saflip_rt_log: the flight log, flight.mcap - a hand-written MCAP writer (no Debian package exists
# for the C++ MCAP library; see include/saflip/rt/log/mcap_writer.hpp) and Foxglove JSON
# schemas/messages. Linked by saflip-fw (its drainer thread) and the simulator.
# Not REALTIME: non-real-time code that allocates, writes files and lets nlohmann-json throw; the
# real-time thread never calls it (it hands telemetry over through rt_loop/telemetry's rings).
find_package(nlohmann_json 3 REQUIRED)
saflip_add_library(NAME saflip_rt_log
  SOURCES
    src/mcap_writer.cpp
    src/foxglove_schemas.cpp
    src/foxglove_messages.cpp
    src/flight_log.cpp
  DEPENDS saflip_core nlohmann_json::nlohmann_json)
