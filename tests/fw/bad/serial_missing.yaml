# saflip-fw --check must refuse this with exit code 2 naming key 'mavlink.serial' (transport serial, no serial section)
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
  transport: serial
  setpoint_rate_hz: 20
  on_link_lost: hold
loop: {rate_hz: 50, priority: 0, lock_memory: true}
calibration:
  lidar_extrinsic: {xyz_m: [0, 0, 0.15], rpy_deg: [0, 10, 0]}
  camera_fov: {hfov_deg: 69.4, vfov_deg: 45}
log_dir: logs
mission_file: ../../../deploy/mission.yaml
