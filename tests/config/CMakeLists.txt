# Loaders of the files people write (DESIGN 8): defaults, every key, and every kind of bad input.
saflip_add_test(NAME test_planner_config SOURCES test_planner_config.cpp LIBS saflip_config)
saflip_add_test(NAME test_extrinsics_file SOURCES test_extrinsics_file.cpp LIBS saflip_camera)
# Routes from QGroundControl: the WGS84 -> map conversion, and the .plan reader's waypoints and
# refusals (its plans are built with nlohmann-json, as QGC's are).
find_package(nlohmann_json 3 REQUIRED)
saflip_add_test(NAME test_wgs84_enu SOURCES test_wgs84_enu.cpp LIBS saflip_config)
saflip_add_test(NAME test_qgc_plan SOURCES test_qgc_plan.cpp LIBS saflip_config nlohmann_json::nlohmann_json)
