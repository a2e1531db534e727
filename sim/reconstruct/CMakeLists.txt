# saflip_sim_reconstruct: `saflip sim reconstruct` - COLMAP (Debian's colmap, run as a program) on a
# mission's rendered captures, scored against the true surface; SQLite (Debian's libsqlite3) reads
# the image ids COLMAP's database assigned.
find_package(SQLite3 REQUIRED)
saflip_add_library(NAME saflip_sim_reconstruct
  SOURCES
    src/colmap_model.cpp
    src/cloud_score.cpp
    src/process.cpp
    src/reconstruct.cpp
    src/recon_report.cpp
  DEPENDS saflip_sim_world saflip_sim_scoring saflip_sim_render saflip_sim_io nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS SQLite::SQLite3)
