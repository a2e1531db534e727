# saflip_drivers_ouster_json: Ouster metadata JSON -> ouster::SensorInfo. Start-up only (not
# REALTIME): nlohmann-json, allocation and exceptions are contained here.
find_package(nlohmann_json 3 REQUIRED)
saflip_add_library(NAME saflip_drivers_ouster_json
  SOURCES src/ouster_metadata.cpp
  DEPENDS saflip_drivers_ouster
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
