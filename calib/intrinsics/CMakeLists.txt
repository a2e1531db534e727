# saflip_calib_intrinsics: chessboard corners (OpenCV detection, the plain corners file), Zhang's
# closed-form initial guess, the Ceres bundle adjustment of intrinsics and view poses, covariance,
# quality gates, the camera file writer and report.html. Host code: exceptions allowed.
saflip_add_library(NAME saflip_calib_intrinsics
  SOURCES
    src/board.cpp
    src/corners_file.cpp
    src/detect.cpp
    src/zhang.cpp
    src/bundle.cpp
    src/quality.cpp
    src/camera_writer.cpp
    src/report_html.cpp
  DEPENDS saflip_camera Eigen3::Eigen
  PRIVATE_DEPENDS Ceres::ceres opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d yaml-cpp)
