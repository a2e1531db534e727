# `saflip sim reconstruct` on a folder without rendered captures: exit 2, colmap/cameras.txt named.
file(REMOVE_RECURSE ${DIR}/empty_mission)
file(MAKE_DIRECTORY ${DIR}/empty_mission)
execute_process(COMMAND ${CLI} sim reconstruct ${DIR}/empty_mission RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "colmap/cameras.txt")
  message(FATAL_ERROR "expected exit 2 naming colmap/cameras.txt, got ${rc}: ${err}")
endif()
