# ctest scenario: a wall with a 30 m gap. The vehicle starts in front of the gap; with range_max
# 24 m the gap's edges (25 m away) are not surface, so the planner sees no surface: HOLD, then
# RETURN as configured (on_no_surface: return), then DONE at the start.
version: 1
name: wall_gap
world:
  kind: plane_wall
  plane_wall: {width_m: 160, height_m: 40, gap_width_m: 30, gap_centre_x_m: 0}
lidar: {model: vlp16, mount_rpy_deg: [0, 10, 0]}
vehicle:
  start: [0, -20, 10, 90]
filter: {range_max_m: 24}
mission: {on_no_surface: return}
geofence: {polygon: [[-80, -60], [80, -60], [80, -1], [-80, -1]], z_min_m: 2, z_max_m: 45}
waypoints:
  - [40, 0, 10]
sim: {max_duration_s: 300}
