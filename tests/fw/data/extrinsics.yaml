# As saflip-calib lidar-camera --camera-mount 0.12,0,-0.08,0,15,0 writes it (figures made up for the
# test: the LiDAR 5 cm ahead of and 15 cm above base_link, pitched 10 deg down).
version: 1
T_camera_lidar: {rows: 4, cols: 4, data: [0, -1, 0, 0, -0.08715574275, 0, -0.9961946981, -0.2040456069, 0.9961946981, 0, -0.08715574275, -0.1271431882, 0, 0, 0, 1]}
T_camera_lidar_definition: p_camera = T_camera_lidar * p_lidar; camera frame as OpenCV's (x right, y down, z forward)
T_base_camera: {rows: 4, cols: 4, data: [0, -0.2588190451, 0.9659258263, 0.12, -1, 0, 0, 0, 0, -0.9659258263, -0.2588190451, -0.08, 0, 0, 0, 1]}
T_base_lidar: {rows: 4, cols: 4, data: [0.984807753, 0, 0.1736481777, 0.05, 0, 1, 0, 0, -0.1736481777, 0, 0.984807753, 0.15, 0, 0, 0, 1]}
std_dev: {rotation_deg: [0.02, 0.02, 0.03], translation_m: [0.002, 0.002, 0.003]}
rms_m: 0.011
