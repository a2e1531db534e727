# saflip_sim_batch: `saflip sim batch` - missions x seeds through the run API (sim::run_mission),
# one table row per run with every metric and the bar verdict (CSV, JSON, HTML summary), shards
# for cluster job arrays and their merge.
find_package(Threads REQUIRED)
saflip_add_library(NAME saflip_sim_batch
  SOURCES src/batch.cpp
  DEPENDS saflip_sim_run nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS saflip_config Threads::Threads)
