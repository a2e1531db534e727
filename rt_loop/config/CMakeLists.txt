# saflip_config: YAML loaders for planner parameters and missions (DESIGN 8). Validates every key
# and turns every problem into a message naming the file, the key and what was expected. Also the
# WGS84 -> map conversion (wgs84_enu.hpp) for routes given in latitude and longitude. Not REALTIME:
# yaml-cpp throws, and loading happens once before flight.
find_package(yaml-cpp REQUIRED)

saflip_add_library(NAME saflip_config
  SOURCES
    src/yaml_reader.cpp
    src/planner_config.cpp
    src/wgs84_enu.cpp
  DEPENDS saflip_core yaml-cpp)
