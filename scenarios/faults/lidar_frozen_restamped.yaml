# Fault: for 2 s the LiDAR driver repeats its last frame stamped anew: the same sensor pose and
# point count as the last frame accepted mark a repeat; hover until fresh frames return.
name: faults_lidar_frozen_restamped
description: frozen LiDAR for 2 s, the repeats stamped anew; hover, then resume
seed: 1
time_limit_s: 60
faults:
  lidar_frozen: [{start_s: 8.0, end_s: 10.0, restamp: true}]
world:
  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 6]}
  obstacles:
    - {name: wall, type: wall, pos_W: [0, 0, 0], yaw_rad: 1.5707963267948966,
       length_m: 1.5, thickness_m: 0.3, height_m: 1.0}
start: {pos_W: [-2, 0, 1], yaw_rad: 0}
mission: {goal_W: [2, 0, 1]}
planner:
  global: {variant: naive}
  replan: never
dwa: {preset: lateral}
criteria:
  goal_radius_m: 0.3
  no_collision: true
  time_limit_s: 60
  avoidance: [{obstacle: wall, side: beside}]
