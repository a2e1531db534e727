# HIL mission (tests/hil, issue 11): sim/missions/plane_wall.yaml trimmed for a real-time flight
# by the real saflip-fw against `saflip sim serve`: the same wall, vehicle and LiDAR, two rows of
# landmarks 18 m long instead of 60 m (a vertical overlap switch, two horizontal sweeps, the
# return), so the flight takes about 45 s of real time (`saflip sim run` on it: DONE in 44 s).
version: 1
name: plane_wall_short
world:
  kind: plane_wall
  plane_wall: {width_m: 160, height_m: 40, ground_depth_m: 80, resolution_m: 10}
lidar: {model: vlp16, mount_rpy_deg: [0, 10, 0]}
vehicle:
  start: [-9, -25, 10, 90]
  gust_std_mps: 0.3
filter: {margin_deg: 0}
geofence: {polygon: [[-80, -60], [80, -60], [80, -1], [-80, -1]], z_min_m: 2, z_max_m: 45}
waypoints:
  - [-9, 0, 10]
  - [9, 0, 10]
  - [9, 0, 20]
  - [-9, 0, 20]
roi: {polygon: [[-16, -3], [16, -3], [16, 3], [-16, 3]], z_min_m: 3, z_max_m: 27, kinds: [face]}
sim: {max_duration_s: 120, imu_rate_hz: 100}
