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
filter: {margin_deg: 0}
# With the default 20 m face span the face direction blends both faces a corner apart, and on this
# short flight (few images, so p5 is the corner's) the images across the corner overlap by 0.61
# (forward p5, `saflip sim run` on this file; 0.75 with 10 m). The 60 m parent mission meets the
# bar with the defaults (0.73); making the default work on this one is still issue 14.
planner: {face_span_m: 10}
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
