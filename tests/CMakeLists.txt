# Test suites (DESIGN 10). support/ is the shared test library (allocation guard, synthetic
# scans), added first so every suite can see its target; every other sub-folder is a suite and
# is picked up by itself.
add_subdirectory(support)
set(SAFLIP_SKIP_SUBDIRECTORIES support)
# A flight-only build (SAFLIP_FLIGHT_ONLY, the cross builds) leaves out the suites of the host
# tools and the host-side checks.
if(SAFLIP_FLIGHT_ONLY)
  list(APPEND SAFLIP_SKIP_SUBDIRECTORIES sim sim_run fuzz hil lint calib render recon mutation)
endif()
saflip_add_subdirectories()
