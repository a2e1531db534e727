# The demo mission `saflip sim run` flies with no argument: a hard-rock open-pit wall (three 12 m
# benches, 70 deg faces, 8 m berms, 0.3 m roughness), whose face has receded by up to 8 m since
# the model the landmarks were drawn on. Two rows of landmarks, one per bench face (the first and
# the second bench); between them the mission sweeps back and forth one vertical step apart, past
# the berm, up to the second row.
version: 1
name: demo_pit

world:
  kind: pit_wall
  pit_wall: {bench_height_m: 12, face_angle_deg: 70, berm_width_m: 8, benches: 3, length_m: 200,
             curvature_per_m: 0.003, roughness_m: 0.3, roughness_wavelength_m: 6, seed: 1}
  recession: {max_m: 8, centre_s_m: 0, half_width_m: 90, vertical_taper: 0.25}

# The VLP-16 sees +-15 deg; tilted 10 deg forward it covers the face below the camera axis too.
lidar: {model: vlp16, rpm: 600, mount_m: [0, 0, 0.15], mount_rpy_deg: [0, 10, 0], range_noise_m: 0.01}

vehicle:
  start: [-36, -14, 8, 90]        # hovering in the pit, facing the wall (+y), near W1
  speed_max_mps: 4
  gust_std_mps: 0.5
  seed: 3

# The paper's parameters and saflip's defaults: no planner or filter keys tuned for this site
# (the face span, the distance at the reference and floor rejection are on by default).
planner: {d_view_m: 20, hfov_deg: 69.4, vfov_deg: 45, gamma_h: 0.8, gamma_v: 0.8, horizon: 5}
safety: {clearance_min_m: 5, step_max_m: 15}
geofence:
  polygon: [[-90, -70], [90, -70], [90, 40], [-90, 40]]
  z_min_m: 2
  z_max_m: 50

# Landmarks on the old model's faces: row 1 on the first bench face, row 2 high on the second, so
# that its images reach the second bench's crest.
waypoints:
  - [-36, 3, 8]
  - [36, 3, 8]
  - [36, 15, 22]
  - [-36, 15, 22]

roi:
  polygon: [[-36, -10], [36, -10], [36, 45], [-36, 45]]   # the stretch between the landmarks
  z_min_m: 1
  z_max_m: 24   # the two bench faces the rows are drawn on, toe to crest
  kinds: [face]

sim: {max_duration_s: 1200}
