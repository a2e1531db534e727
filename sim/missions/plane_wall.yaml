# ctest scenario: a flat vertical wall, two rows of landmarks. The simplest check of viewing
# distance, overlap and the vertical overlap switch.
version: 1
name: plane_wall
world:
  kind: plane_wall
  plane_wall: {width_m: 160, height_m: 40, ground_depth_m: 80, resolution_m: 10}
lidar: {model: vlp16, mount_rpy_deg: [0, 10, 0]}
vehicle:
  start: [-30, -25, 10, 90]
  gust_std_mps: 0.3
geofence: {polygon: [[-80, -60], [80, -60], [80, -1], [-80, -1]], z_min_m: 2, z_max_m: 45}
waypoints:
  - [-30, 0, 10]
  - [30, 0, 10]
  - [30, 0, 20]
  - [-30, 0, 20]
roi: {polygon: [[-38, -3], [38, -3], [38, 3], [-38, 3]], z_min_m: 3, z_max_m: 27, kinds: [face]}
sim: {max_duration_s: 900}
