# saflip_config: YAML loaders for planner parameters and missions (DESIGN 8). Validates every key
# and turns every problem into a message naming the file, the key and what was expected. Not
# REALTIME: yaml-cpp throws, and loading happens once before flight.
find_package(yaml-cpp REQUIRED)

saflip_add_library(NAME saflip_config
  SOURCES
    src/yaml_reader.cpp
    src/planner_config.cpp
  DEPENDS saflip_core yaml-cpp)
