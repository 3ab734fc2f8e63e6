# The paper's gallery inspection ("Field Experiments"): a corridor 3 m wide and 3 m high with
# obstacles along its walls, then a 90 deg left turn through a door (2 m wide, occluded from
# the start) into a room with an unexpected column, to the room's centre and back to the take-
# off point. Field set-up: LiDAR odometry (drifting, corrected by the height fusion), size-aware
# RRT* replanned when the path ahead becomes invalid, lateral preset.
# The corridor is y in [-1.5, 1.5] along x; the room x in [8, 13], y in [1.6, 6].
name: gallery
description: Gallery, 3 m corridor with obstacles on its walls, a 90 deg turn through an occluded door into a room with an unexpected column, and back (drift + height fusion, replanning)
seed: 1
time_limit_s: 240
world:
  arena: {type: box, min_W: [-1, -1.5, 0], max_W: [13, 6, 3]}
  obstacles:
    - {name: wall_left_a, type: box, pos_W: [4.1, 1.55, 1.5], size_m: [10.2, 0.1, 3.0]}
    - {name: wall_left_b, type: box, pos_W: [12.1, 1.55, 1.5], size_m: [1.8, 0.1, 3.0]}
    - {name: room_wall, type: box, pos_W: [8.0, 3.8, 1.5], size_m: [0.1, 4.4, 3.0]}
    - {name: cabinet_1, type: box, pos_W: [2.5, -1.0, 0.75], size_m: [0.8, 1.0, 1.5]}
    - {name: cabinet_2, type: box, pos_W: [5.0, 1.0, 0.75], size_m: [0.8, 1.0, 1.5]}
    - {name: cabinet_3, type: box, pos_W: [7.5, -1.0, 0.75], size_m: [0.6, 1.0, 1.5]}
    - {name: column, type: cylinder, pos_W: [10.2, 3.2, 1.25], radius_m: 0.25, height_m: 2.5}
start: {pos_W: [0, 0, 1], yaw_rad: 0}
mission: {goals_W: [[10.4, 4.6, 1], [0, 0, 1]]}
planner:
  global: {variant: rrt_star_size_aware, max_iterations: 3000, k_height: 5.0}
  replan: when_invalid
dwa: {preset: lateral}
localization: {mode: drift, height_fusion: true}
criteria:
  goal_radius_m: 0.3
  no_collision: true
  time_limit_s: 240
