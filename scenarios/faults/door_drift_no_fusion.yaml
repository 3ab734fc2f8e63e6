# The paper's drift experiment ("Localization", the blocked door): LiDAR odometry whose z drifts
# until it reads 1 m too high (F-LOAM "estimated that it was at 2m instead of 1m"), with the
# height fusion off. A corridor 4 m wide and 3 m high is closed by a wall with a door 1.4 m wide
# and 2 m high at x = 5 m; the goal is 3 m behind it. The z error grows at 0.1 m/s over
# [2, 12) s, while the drone flies towards the door.
# What happens here (docs/decisions.md "The blocked door"): the door does not stay shut. The map
# and the drone drift together: the drone sinks with its estimate until the floor it maps (1 m
# too high) stops it, 0.75 m above the true floor at an estimated 1.85 m; the old lintel at its
# estimated height is cleared by the rays through the shifted door within a few scans, and it
# passes the door as without drift (the 13 s halt before it is the narrow door's, ground truth
# too). It then cannot reach the goal: the goal's height is 0.85 m below the floor it believes
# in. Expected outcome: stuck, without a contact.
name: faults_door_drift_no_fusion
description: the paper's blocked-door drift (odometry z 1 m too high) with the height fusion off; stuck above the goal, 1 m too high in its own estimate
seed: 1
time_limit_s: 90
world:
  arena: {type: box, min_W: [-1, -2, 0], max_W: [10, 2, 3]}
  obstacles:
    - {name: door_wall_left, type: box, pos_W: [5, 1.35, 1.5], size_m: [0.2, 1.3, 3.0]}
    - {name: door_wall_right, type: box, pos_W: [5, -1.35, 1.5], size_m: [0.2, 1.3, 3.0]}
    - {name: door_wall_lintel, type: box, pos_W: [5, 0, 2.5], size_m: [0.2, 1.4, 1.0]}
start: {pos_W: [0, 0, 1], yaw_rad: 0}
mission: {goal_W: [8, 0, 1]}
planner:
  global: {variant: naive}
  replan: never
dwa: {preset: lateral}
localization: {mode: drift, height_fusion: false}
faults:
  odometry_z_drift: [{start_s: 2.0, end_s: 12.0, rate_mps: 0.1}]
criteria:
  outcome: stuck
  no_collision: true
