# ctest scenario: an external 90-degree building corner, as in the paper's outdoor experiment. The
# planner sweeps the west face, turns the corner with the face, and sweeps the south face: 60 m of
# each, as along a warehouse or a crusher building (going round the corner the images all hold the
# corner and the ground beyond it, so they overlap more than gamma_H; the straight faces set the
# median).
version: 1
name: building_corner
world:
  kind: building
  building: {x_min_m: 0, x_max_m: 80, y_min_m: 0, y_max_m: 80, height_m: 30, ground_margin_m: 80}
lidar: {model: vlp16, mount_rpy_deg: [0, 10, 0]}
vehicle:
  start: [-22, 60, 10, 0]
  gust_std_mps: 0.3
geofence: {polygon: [[-70, -70], [100, -70], [100, 100], [-70, 100]], z_min_m: 2, z_max_m: 45}
# Progress toward a landmark counts only in the face's tangent plane, so a landmark around the
# corner would already count as reached at the corner: the route marks the corner itself.
waypoints:
  - [0, 60, 10]
  - [0, 0, 10]
  - [60, 0, 10]
roi:
  polygon: [[-3, -3], [64, -3], [64, 3], [3, 3], [3, 64], [-3, 64]]
  z_min_m: 3
  z_max_m: 17
  kinds: [face]
sim: {max_duration_s: 900}
