# saflip_config: YAML loaders for planner parameters and missions (DESIGN 8). Validates every key
# and turns every problem into a message naming the file, the key and what was expected. A
# mission's waypoints may come from a QGroundControl plan (qgc_plan.hpp, nlohmann-json) mapped to
# `map` about a geodetic origin (wgs84_enu.hpp). Not REALTIME: yaml-cpp and nlohmann-json throw,
# and loading happens once before flight.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

saflip_add_library(NAME saflip_config
  SOURCES
    src/yaml_reader.cpp
    src/planner_config.cpp
    src/wgs84_enu.cpp
    src/qgc_plan.cpp
  DEPENDS saflip_core yaml-cpp
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
