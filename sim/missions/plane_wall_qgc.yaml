# plane_wall with its route drawn in QGroundControl: the same four landmarks, read from
# plane_wall.plan (QGC's plan format: take-off, four waypoints at 10 and 20 m relative altitude,
# return to launch) and mapped to map about an origin near the Aitik open pit, Gällivare (a
# plausible site, not a surveyed point). The plan's latitudes and longitudes are plane_wall's map
# waypoints converted about that origin; tests/config/test_qgc_plan.cpp checks that this file gives
# plane_wall's waypoints within 1 cm.
version: 1
name: plane_wall_qgc
world:
  kind: plane_wall
  plane_wall: {width_m: 160, height_m: 40, ground_depth_m: 80, resolution_m: 10}
lidar: {model: vlp16, mount_rpy_deg: [0, 10, 0]}
vehicle:
  start: [-30, -25, 10, 90]
  gust_std_mps: 0.3
geofence: {polygon: [[-80, -60], [80, -60], [80, -1], [-80, -1]], z_min_m: 2, z_max_m: 45}
waypoints:
  qgc_plan: plane_wall.plan
  origin: {lat_deg: 67.0735, lon_deg: 20.955, alt_amsl_m: 385}
roi: {polygon: [[-38, -3], [38, -3], [38, 3], [-38, 3]], z_min_m: 3, z_max_m: 27, kinds: [face]}
sim: {max_duration_s: 900}
