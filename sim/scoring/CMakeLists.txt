# saflip_sim_scoring: DESIGN 7.1 metrics from ground truth (captures, viewing-distance error,
# forward/side overlap, coverage, clearance, path length, return home) and metrics.json.
saflip_add_library(NAME saflip_sim_scoring
  SOURCES
    src/camera.cpp
    src/captures.cpp
    src/stats.cpp
    src/ground_truth.cpp
    src/score.cpp
    src/metrics.cpp
    src/image_scores_csv.cpp
  DEPENDS saflip_sim_world saflip_core nlohmann_json::nlohmann_json
  PRIVATE_DEPENDS saflip_sim_common)
