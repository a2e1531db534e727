# saflip-fw must not link sim/ or calib/ (DESIGN 2): LIBS is its transitive link closure, collected at
cmake_policy(SET CMP0057 NEW)
# configure time. It must hold the firmware's own libraries (so the walk is not vacuous) and none
# of the simulator's or its heavy host libraries.
foreach(lib IN LISTS LIBS)
  if(lib MATCHES "^saflip_(sim|calib)" OR lib MATCHES "(embree|assimp|Embree|Assimp|ceres|Ceres|opencv)")
    message(FATAL_ERROR "saflip-fw links ${lib} (closure: ${LIBS})")
  endif()
endforeach()
foreach(required saflip_fw_config saflip_camera saflip_core)
  if(NOT required IN_LIST LIBS)
    message(FATAL_ERROR "the link closure misses ${required}: the walk is broken (closure: ${LIBS})")
  endif()
endforeach()
