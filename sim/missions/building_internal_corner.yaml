# An internal 90-degree building corner (an L-shaped building, sim/missions/building_l.obj): the
# planner sweeps the face y = 30 toward the corner at (30, 30) and then the face x = 30 away from
# it, one row at 10 m, 20 m from each face: it stops at (50, 50), 20 m from both, and turns there
# a little at a time (README, "The planner").
version: 1
name: building_internal_corner
world:
  kind: mesh
  mesh: {path: building_l.obj}
lidar: {model: vlp16, mount_rpy_deg: [0, 10, 0]}
vehicle:
  start: [72, 52, 10, -90]
  gust_std_mps: 0.3
geofence: {polygon: [[-70, -70], [150, -70], [150, 150], [-70, 150]], z_min_m: 2, z_max_m: 45}
# The route marks the corner itself, as building_corner.yaml does.
waypoints:
  - [72, 30, 10]
  - [30, 30, 10]
  - [30, 72, 10]
# A mesh has no surface kinds: the strips along the two faces, above the ground and below the roof.
roi:
  polygon: [[27, 27], [76, 27], [76, 33], [33, 33], [33, 76], [27, 76]]
  z_min_m: 3
  z_max_m: 17
sim: {max_duration_s: 900}
