# ctest label recon: the short wall with overlaps of 0.2: too little for structure from motion.
# One step of horizon: five 22 m steps reach past what one scan shows of the wall.
# Small enough for COLMAP on two cores inside CI; the full demo is a documented command.
version: 1
name: recon_short_wall_gamma02
world:
  kind: plane_wall
  plane_wall: {width_m: 320, height_m: 40, ground_depth_m: 80, resolution_m: 10}
lidar: {model: vlp16, mount_rpy_deg: [0, 10, 0]}
vehicle:
  start: [-30, -25, 12, 90]
  gust_std_mps: 0.3
planner: {gamma_h: 0.2, gamma_v: 0.2, horizon: 1}
safety: {step_max_m: 30}
filter: {margin_deg: 0}
geofence: {polygon: [[-150, -60], [150, -60], [150, -1], [-150, -1]], z_min_m: 2, z_max_m: 45}
waypoints:
  - [-30, 0, 12]
  - [30, 0, 12]
roi: {polygon: [[-30, -3], [30, -3], [30, 3], [-30, 3]], z_min_m: 6, z_max_m: 18, kinds: [face]}
sim: {max_duration_s: 600, images: true, image_width: 640, image_height: 480}
