# saflip_sim_log: flight.mcap - a hand-written MCAP writer (no Debian package exists for the C++
# MCAP library; see include/saflip/sim/log/mcap_writer.hpp) and Foxglove JSON schemas/messages.
saflip_add_library(NAME saflip_sim_log
  SOURCES
    src/mcap_writer.cpp
    src/foxglove_schemas.cpp
    src/foxglove_messages.cpp
    src/flight_log.cpp
  DEPENDS saflip_core nlohmann_json::nlohmann_json)
