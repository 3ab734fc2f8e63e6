# Fault: the pose estimate (and the sensor poses with it) jumps 0.5 m sideways for 1 s, as a
# relocalization would, and back. The navigator cannot tell which estimate is right: it flies
# on the estimate; the map holds the frames of that second shifted by 0.5 m.
name: faults_pose_jump
description: the pose estimate jumps 0.5 m sideways for 1 s mid-flight, then back
seed: 1
time_limit_s: 60
faults:
  pose: [{start_s: 8.0, end_s: 9.0, offset_W: [0, 0.5, 0]}]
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
