# saflip_drivers_ouster_json: Ouster metadata JSON -> ouster::SensorInfo. Start-up only: it
# allocates, but it is flight code (saflip-fw reads the metadata), so REALTIME: nlohmann-json is
# used without exceptions (parse with allow_exceptions=false, every type checked before a get).
find_package(nlohmann_json 3 REQUIRED)
saflip_add_library(NAME saflip_drivers_ouster_json REALTIME
  SOURCES src/ouster_metadata.cpp
  DEPENDS saflip_drivers_ouster
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json)
