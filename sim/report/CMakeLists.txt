# saflip_sim_report: the self-contained report.html (inline SVG plots, metrics table).
saflip_add_library(NAME saflip_sim_report
  SOURCES
    src/svg.cpp
    src/unroll.cpp
    src/report_html.cpp
  DEPENDS saflip_sim_scoring nlohmann_json::nlohmann_json)
