# A camera file as saflip-calib intrinsics writes its ROS camera_info part (OpenCV's left camera).
image_width: 640
image_height: 480
camera_name: left
camera_matrix: {rows: 3, cols: 3, data: [536.4626, 0, 342.3687, 0, 536.4149, 235.549, 0, 0, 1]}
distortion_model: plumb_bob
distortion_coefficients: {rows: 1, cols: 5, data: [-0.27864, 0.06717, 0.001824, -0.000343, 0]}
rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}
projection_matrix: {rows: 3, cols: 4, data: [536.4626, 0, 342.3687, 0, 0, 536.4149, 235.549, 0, 0, 0, 1, 0]}
