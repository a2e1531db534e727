# An example mission (DESIGN 4.4, 8): landmarks in map (ENU, metres, relative to the autopilot's
# EKF origin), the geofence and the planner's keys. Rehearse it first: `saflip sim run` takes the
# same sections inside a simulator mission file.
version: 1
planner: {d_view_m: 20, hfov_deg: 69.4, vfov_deg: 45, gamma_h: 0.8, gamma_v: 0.8, horizon: 5}
safety: {clearance_min_m: 5, step_max_m: 15, lidar_max_age_s: 0.5, imu_max_age_s: 0.1, pose_max_age_s: 0.1,
         hold_timeout_s: 10}
geofence: {polygon: [[-80, -60], [80, -60], [80, -1], [-80, -1]], z_min_m: 2, z_max_m: 45}
waypoints:
  - [-30, 0, 10]
  - [30, 0, 10]
  - [30, 0, 20]
  - [-30, 0, 20]
