# HIL mission (tests/hil, issue 11): sim/missions/building_corner.yaml trimmed for a real-time
# flight by the real saflip-fw against `saflip sim serve`: the same building and vehicle, the two
# faces 30 m long instead of 60 m each side of the corner, so the flight (around the corner and
# back) takes about 2 minutes of real time (`saflip sim run` on it: DONE in 126 s).
version: 1
name: building_corner_short
world:
  kind: building
  building: {x_min_m: 0, x_max_m: 80, y_min_m: 0, y_max_m: 80, height_m: 30, ground_margin_m: 80}
lidar: {model: vlp16, mount_rpy_deg: [0, 10, 0]}
vehicle:
  start: [-22, 30, 10, 0]
  gust_std_mps: 0.3
# saflip's defaults: `saflip sim run` on this file gives forward overlap median 0.82, p5 0.74 (the
# corner's images; 0.61 before the face span stopped trusting chords between edge points).
geofence: {polygon: [[-70, -70], [100, -70], [100, 100], [-70, 100]], z_min_m: 2, z_max_m: 45}
waypoints:
  - [0, 30, 10]
  - [0, 0, 10]
  - [30, 0, 10]
roi:
  polygon: [[-3, -3], [34, -3], [34, 3], [3, 3], [3, 34], [-3, 34]]
  z_min_m: 3
  z_max_m: 17
  kinds: [face]
sim: {max_duration_s: 240, imu_rate_hz: 100}
