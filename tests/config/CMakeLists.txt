# Loaders of the files people write (DESIGN 8): defaults, every key, and every kind of bad input.
saflip_add_test(NAME test_planner_config SOURCES test_planner_config.cpp LIBS saflip_config)
saflip_add_test(NAME test_extrinsics_file SOURCES test_extrinsics_file.cpp LIBS saflip_camera)
# The WGS84 -> map conversion against closed forms and round trips.
saflip_add_test(NAME test_wgs84_enu SOURCES test_wgs84_enu.cpp LIBS saflip_config)
