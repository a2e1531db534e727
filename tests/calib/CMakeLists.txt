# saflip-calib (issue 12): the camera models and file, the intrinsics solve against OpenCV's
# calibrateCamera on OpenCV's own images (golden), synthetic truth, and the CLI's exit codes.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
saflip_add_test(NAME test_camera_model SOURCES test_camera_model.cpp LIBS saflip_camera opencv_core opencv_calib3d)
# calibrateCamera is the reference here (and in bench/), never in the product.
saflip_add_test(NAME test_calib_golden SOURCES test_calib_golden.cpp
                LIBS saflip_calib_intrinsics opencv_core opencv_calib3d LABELS golden)
saflip_add_test(NAME test_calib_cli SOURCES test_calib_cli.cpp LIBS saflip_camera opencv_core opencv_imgcodecs)
target_compile_definitions(test_calib_cli PRIVATE SAFLIP_CALIB_CLI="$<TARGET_FILE:saflip_calib_cli>")
add_dependencies(test_calib_cli saflip_calib_cli)
saflip_add_test(NAME test_intrinsics_synthetic SOURCES test_intrinsics_synthetic.cpp
                LIBS saflip_calib_intrinsics saflip_sim_calib_data)
find_package(yaml-cpp REQUIRED)
saflip_add_test(NAME test_lidar_camera SOURCES test_lidar_camera.cpp LIBS saflip_camera yaml-cpp Eigen3::Eigen TIMEOUT 600)
target_compile_definitions(test_lidar_camera PRIVATE SAFLIP_CALIB_CLI="$<TARGET_FILE:saflip_calib_cli>"
                                                     SAFLIP_CLI="$<TARGET_FILE:saflip_cli>")
add_dependencies(test_lidar_camera saflip_calib_cli saflip_cli)
saflip_add_test(NAME test_camera_mission SOURCES test_camera_mission.cpp LIBS saflip_sim_run saflip_camera)
saflip_add_test(NAME test_calib_data_noise SOURCES test_calib_data_noise.cpp
                LIBS saflip_calib_intrinsics saflip_sim_calib_data yaml-cpp)
