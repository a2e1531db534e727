# ctest label recon (issue "does the inspection reconstruct?"): a short mission rendered and
# reconstructed by COLMAP, its figures checked and its cloud-to-mesh distances cross-checked with
# CloudCompare; the same mission with overlaps of 0.2 must reconstruct worse. About 3-4 minutes on
# two cores; skipped (with a message) where colmap or CloudCompare is not installed.
if(NOT TARGET saflip_cli)  # flight-only cross builds have no simulator
  return()
endif()
find_program(SAFLIP_COLMAP colmap)
find_program(SAFLIP_CLOUDCOMPARE CloudCompare)
find_package(Python3 COMPONENTS Interpreter)
if(NOT SAFLIP_COLMAP OR NOT SAFLIP_CLOUDCOMPARE OR NOT Python3_FOUND)
  message(WARNING "colmap, CloudCompare or python3 not found: the recon tests are not built "
                  "(toolchain/install-deps.sh installs them)")
  return()
endif()
set(out ${CMAKE_CURRENT_BINARY_DIR}/out)
set(check ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_reconstruction.py)
foreach(m short_wall short_wall_gamma02)
  add_test(NAME recon.${m}.Fly
           COMMAND $<TARGET_FILE:saflip_cli> sim run ${CMAKE_CURRENT_SOURCE_DIR}/${m}.yaml --out ${out} --quiet)
  set_tests_properties(recon.${m}.Fly PROPERTIES FIXTURES_SETUP recon_${m}_flown LABELS recon TIMEOUT 900)
  add_test(NAME recon.${m}.Reconstruct
           COMMAND $<TARGET_FILE:saflip_cli> sim reconstruct ${out}/recon_${m} --restart --threads 2)
  set_tests_properties(recon.${m}.Reconstruct PROPERTIES FIXTURES_REQUIRED recon_${m}_flown
                       FIXTURES_SETUP recon_${m}_built LABELS recon TIMEOUT 1200 RUN_SERIAL TRUE)
endforeach()
add_test(NAME recon.short_wall.MeetsTheBars COMMAND ${check} bars ${out}/recon_short_wall)
set_tests_properties(recon.short_wall.MeetsTheBars PROPERTIES FIXTURES_REQUIRED recon_short_wall_built
                     LABELS recon TIMEOUT 60)
add_test(NAME recon.short_wall.CloudToMeshAgreesWithCloudCompare COMMAND ${check} cloudcompare ${out}/recon_short_wall)
set_tests_properties(recon.short_wall.CloudToMeshAgreesWithCloudCompare PROPERTIES
                     FIXTURES_REQUIRED recon_short_wall_built LABELS recon TIMEOUT 600)
add_test(NAME recon.short_wall_gamma02.ReconstructsWorse
         COMMAND ${check} weaker ${out}/recon_short_wall_gamma02 ${out}/recon_short_wall)
set_tests_properties(recon.short_wall_gamma02.ReconstructsWorse PROPERTIES
                     FIXTURES_REQUIRED "recon_short_wall_built;recon_short_wall_gamma02_built" LABELS recon TIMEOUT 60)
# A folder with no rendered captures is bad input (exit 2, the file named).
add_test(NAME recon.NoCapturesIsBadInput
         COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:saflip_cli> -DDIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/no_captures.cmake)
set_tests_properties(recon.NoCapturesIsBadInput PROPERTIES LABELS unit TIMEOUT 60)
