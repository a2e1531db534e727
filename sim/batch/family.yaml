# The scenario family of issue 14 (`saflip sim batch sim/batch/family.yaml`): site models none
# of the shipped missions was tuned on, flown with saflip's defaults (no planner or filter keys).
# Pit walls: landmark rows on the first and second bench faces, drawn on the unreceded model; the
# start is 17 m in front of the first landmark. Curvature > 0 is concave in plan, < 0 convex.
# - Row 1 at max(6, min(h/2, 7)) m: never lower than 6 m over the floor (clearance_min is 5 m).
# - Row 2 at max(2h - 7, h + 10) m, at least 1 m below the second crest: 2h - 7 so that its images
#   reach the second crest, and at least 10 m over the first crest (as the demo's row is) so that
#   the first crest lies below its images and the second face is what they hold d_view to. Rows at
#   2h - 7 alone (9, 13, 17 and 23 m for h = 8, 10, 12, 15) sat 1-8 m over the first crest: the
#   vehicle held d_view to that crest, the second face's top was more than 1.5 d_view away, and
#   no planner holding d_view could cover it (coverage 0.68-0.84, every seed).
version: 1
name: family
seeds: 10
scenarios:
  - name: pit_h8_a55_b4_convex
    description: "8 m benches, 55 deg faces, 4 m berms, convex in plan (-0.003 /m), 0.3 m rough, receded 8 m"
    mission: ../missions/demo_pit.yaml
    set:
      world:
        pit_wall: {bench_height_m: 8, face_angle_deg: 55, berm_width_m: 4, benches: 3, curvature_per_m: -0.003,
                   roughness_m: 0.3}
        recession: {max_m: 8}
      vehicle: {start: [-36, -14, 6.0, 90]}
      geofence: {polygon: [[-90, -70], [90, -70], [90, 55], [-90, 55]], z_min_m: 2, z_max_m: 41}
      waypoints: [[-36, 4.2, 6.0], [36, 4.2, 6.0], [36, 14.5, 15.0], [-36, 14.5, 15.0]]
      roi: {polygon: [[-36, -10], [36, -10], [36, 25], [-36, 25]], z_min_m: 1, z_max_m: 16, kinds: [face]}
  - name: pit_h20_a80_b12_concave
    description: "20 m benches, 80 deg faces, 12 m berms, concave (0.003 /m), 0.3 m rough, receded 8 m"
    mission: ../missions/demo_pit.yaml
    set:
      world:
        pit_wall: {bench_height_m: 20, face_angle_deg: 80, berm_width_m: 12, benches: 3, curvature_per_m: 0.003,
                   roughness_m: 0.3}
        recession: {max_m: 8}
      vehicle: {start: [-36, -14, 7.0, 90]}
      geofence: {polygon: [[-90, -70], [90, -70], [90, 59], [-90, 59]], z_min_m: 2, z_max_m: 65}
      waypoints: [[-36, 1.2, 7.0], [36, 1.2, 7.0], [36, 17.8, 33.0], [-36, 17.8, 33.0]]
      roi: {polygon: [[-36, -10], [36, -10], [36, 29], [-36, 29]], z_min_m: 1, z_max_m: 40, kinds: [face]}
  - name: pit_h15_a60_b8_rough
    description: "four 15 m benches, 60 deg faces, concave (0.004 /m), 0.5 m rough, receded 6 m"
    mission: ../missions/demo_pit.yaml
    set:
      world:
        pit_wall: {bench_height_m: 15, face_angle_deg: 60, berm_width_m: 8, benches: 4, curvature_per_m: 0.004,
                   roughness_m: 0.5}
        recession: {max_m: 6}
      vehicle: {start: [-36, -14, 7.0, 90]}
      geofence: {polygon: [[-90, -70], [90, -70], [90, 65], [-90, 65]], z_min_m: 2, z_max_m: 55}
      waypoints: [[-36, 4.0, 7.0], [36, 4.0, 7.0], [36, 22.4, 25.0], [-36, 22.4, 25.0]]
      roi: {polygon: [[-36, -10], [36, -10], [36, 35], [-36, 35]], z_min_m: 1, z_max_m: 30, kinds: [face]}
  - name: pit_h12_a70_recession10
    description: "12 m benches, 70 deg, 8 m berms, concave, 0.3 m rough, receded 10 m"
    mission: ../missions/demo_pit.yaml
    set:
      world:
        pit_wall: {bench_height_m: 12, face_angle_deg: 70, berm_width_m: 8, benches: 3, curvature_per_m: 0.003,
                   roughness_m: 0.3}
        recession: {max_m: 10}
      vehicle: {start: [-36, -14, 6.0, 90]}
      geofence: {polygon: [[-90, -70], [90, -70], [90, 57], [-90, 57]], z_min_m: 2, z_max_m: 49}
      waypoints: [[-36, 2.2, 6.0], [36, 2.2, 6.0], [36, 16.0, 22.0], [-36, 16.0, 22.0]]
      roi: {polygon: [[-36, -10], [36, -10], [36, 27], [-36, 27]], z_min_m: 1, z_max_m: 24, kinds: [face]}
  - name: pit_h10_a65_row6m
    description: "10 m benches, 65 deg, 6 m berms, first row flown 6 m above the floor, 0.2 m rough, receded 4 m"
    mission: ../missions/demo_pit.yaml
    set:
      world:
        pit_wall: {bench_height_m: 10, face_angle_deg: 65, berm_width_m: 6, benches: 3, curvature_per_m: 0.0,
                   roughness_m: 0.2}
        recession: {max_m: 4}
      vehicle: {start: [-36, -14, 6.0, 90]}
      geofence: {polygon: [[-90, -70], [90, -70], [90, 55], [-90, 55]], z_min_m: 2, z_max_m: 45}
      waypoints: [[-36, 2.8, 6.0], [36, 2.8, 6.0], [36, 14.9, 19.0], [-36, 14.9, 19.0]]
      roi: {polygon: [[-36, -10], [36, -10], [36, 25], [-36, 25]], z_min_m: 1, z_max_m: 20, kinds: [face]}
  - name: demo_pit
    description: "the shipped demo: three 12 m benches, 70 deg, 8 m berms, concave, 0.3 m rough, receded 8 m"
    mission: ../missions/demo_pit.yaml
  - name: plane_wall
    description: "the shipped flat vertical wall, two rows 10 m apart"
    mission: ../missions/plane_wall.yaml
  - name: building_corner
    description: "the shipped external 90 deg building corner, one row at 10 m"
    mission: ../missions/building_corner.yaml
  - name: building_internal_corner
    description: "the shipped internal 90 deg corner of an L-shaped building (a mesh site model), one row at 10 m"
    mission: ../missions/building_internal_corner.yaml
  - name: building_8m
    description: "a building face flown 8 m above flat ground, two rows (8 m and 16 m), round the external corner"
    mission: ../missions/building_corner.yaml
    set:
      vehicle: {start: [-22, 60, 8, 0]}
      waypoints: [[0, 60, 8], [0, 0, 8], [60, 0, 8], [60, 0, 16], [0, 0, 16], [0, 60, 16]]
      roi: {polygon: [[-3, -3], [64, -3], [64, 3], [3, 3], [3, 64], [-3, 64]], z_min_m: 2, z_max_m: 22, kinds: [face]}
  - name: wall_gap_10m
    description: "a flat wall with a 10 m gap between the landmarks, flown across the gap"
    mission: ../missions/plane_wall.yaml
    set:
      world: {plane_wall: {gap_width_m: 10, gap_centre_x_m: 0}}
  - name: plane_wall_takeoff_120m
    description: "the flat wall from a take-off point 120 m away, 4 m below the first row: climb, transit, inspect"
    mission: ../missions/plane_wall.yaml
    set:
      vehicle: {start: [-30, -120, 6, 90]}
      geofence: {polygon: [[-80, -130], [80, -130], [80, -1], [-80, -1]], z_min_m: 2, z_max_m: 45}
