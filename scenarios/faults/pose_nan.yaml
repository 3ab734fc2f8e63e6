# Fault: the pose estimate turns NaN for 1 s mid-flight. The navigator refuses it at its
# boundary (nothing reaches the map or the planners) and hovers until a finite pose returns.
name: faults_pose_nan
description: the pose estimate is NaN for 1 s mid-flight; hover, then resume
seed: 1
time_limit_s: 60
faults:
  pose: [{start_s: 8.0, end_s: 9.0, nan: true}]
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
