# calib (DESIGN 2): saflip-calib, the integrator's calibration tool. A host tool: Ceres and OpenCV
# (chessboard detection only) are allowed here, and the firmware never links this folder. The camera
# models and the camera- and extrinsics-file readers the firmware needs live in rt_loop/camera.
find_package(yaml-cpp REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

saflip_add_subdirectories()
