# As saflip-calib lidar-camera writes it without --camera-mount: T_camera_lidar only.
version: 1
T_camera_lidar: {rows: 4, cols: 4, data: [0, -1, 0, 0, -0.08715574275, 0, -0.9961946981, -0.2040456069, 0.9961946981, 0, -0.08715574275, -0.1271431882, 0, 0, 0, 1]}
rms_m: 0.011
