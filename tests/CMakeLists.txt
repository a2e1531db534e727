# Test suites (DESIGN 10). support/ is the shared test library (allocation guard, synthetic
# scans); every other sub-folder is a suite and is picked up by itself.
saflip_add_subdirectories()
