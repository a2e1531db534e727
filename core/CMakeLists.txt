# saflip_core: pure algorithms (DESIGN 2). Eigen and the standard library only; no I/O, no
# exceptions, no allocation after initialisation. Exports headers under include/saflip/core/.
saflip_add_library(NAME saflip_core REALTIME
  SOURCES
    src/frames.cpp
    src/organised_index.cpp
    src/planner_params.cpp
    src/view_step.cpp
    src/horizon.cpp
    src/surface_filter.cpp
    src/safety.cpp
    src/mission.cpp
    src/planner.cpp
    src/cut_clearance.cpp
    src/scan_deskew.cpp
  DEPENDS Eigen3::Eigen)
