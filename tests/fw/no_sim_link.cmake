# saflip-fw must not link sim/ (DESIGN 2): LIBS is its transitive link closure, collected at
cmake_policy(SET CMP0057 NEW)
# configure time. It must hold the firmware's own libraries (so the walk is not vacuous) and none
# of the simulator's or its heavy host libraries.
foreach(lib IN LISTS LIBS)
  if(lib MATCHES "^saflip_sim" OR lib MATCHES "(embree|assimp|Embree|Assimp)")
    message(FATAL_ERROR "saflip-fw links ${lib} (closure: ${LIBS})")
  endif()
endforeach()
foreach(required saflip_fw_config saflip_core)
  if(NOT required IN_LIST LIBS)
    message(FATAL_ERROR "the link closure misses ${required}: the walk is broken (closure: ${LIBS})")
  endif()
endforeach()
