# a mission whose second waypoint has two coordinates (used by mission_file_bad.yaml)
version: 1
waypoints:
  - [0, 0, 10]
  - [5, 10]
