# saflip-fw --check must refuse this with exit code 2 naming key 'waypoints.qgc_plan' in mission_qgc_plan.yaml
# (its inline route is a QGroundControl plan with a landing, qgc_land.plan, found beside this file)
version: 1
lidar:
  model: vlp16
  port: 2368
  bind_address: 0.0.0.0
imu:
  kind: dronecan
  can_interface: can0
  node_id: 42
mavlink:
  transport: udp
  udp: {bind_address: 0.0.0.0, port: 14540}
  setpoint_rate_hz: 20
  on_link_lost: hold
loop: {rate_hz: 50, priority: 0, lock_memory: true}
calibration:
  lidar_extrinsic: {xyz_m: [0, 0, 0.15], rpy_deg: [0, 10, 0]}
  camera_fov: {hfov_deg: 69.4, vfov_deg: 45}
log_dir: logs
waypoints:
  qgc_plan: qgc_land.plan
  origin: {lat_deg: 67.0735, lon_deg: 20.955, alt_amsl_m: 385}
