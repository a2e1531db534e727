# The demo mission (sim/missions/demo_pit.yaml) with overlaps of 0.2 instead of 0.8: the low-overlap
# row of the README's reconstruction table (issue 15). Everything else is the demo's, except what 0.2
# needs to be flown at all: its 22 m steps are longer than the demo's step_max_m of 15, and with the
# demo's horizon of 5 (or 2 or 3, step_max_m 15 or 30) the flight ends at the first landmark without
# a capture (a safety veto: a scan point closer than clearance_min), so one step of horizon, as in
# tests/recon/short_wall_gamma02.yaml.
# Even so the planner does not fly the demo's sweeps at this overlap: it reaches 2 of the 4 landmarks
# and a safety veto ends the inspection after 7 captures (see the README). The first sweep flies; the
# trouble starts with the first vertical step (13 m up the face, about one 12 m bench), and is the
# same with the wall straight (curvature_per_m: 0). Not run by ctest; the command is
#   saflip sim run --images tests/recon/demo_pit_gamma02.yaml && saflip sim reconstruct out/demo_pit_gamma02
version: 1
name: demo_pit_gamma02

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

# The demo's planner but for the overlaps (and the horizon and step they need, above).
planner: {d_view_m: 20, hfov_deg: 69.4, vfov_deg: 45, gamma_h: 0.2, gamma_v: 0.2, horizon: 1}
safety: {clearance_min_m: 5, step_max_m: 30}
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
