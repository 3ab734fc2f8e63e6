# The paper's drift experiment ("Localization", the blocked door) with the height fusion on: the
# same corridor, door and odometry z drift as door_drift_no_fusion.yaml (1 m too high by
# t = 12 s). The fusion takes z increments from the downward rangefinder with weight 1 - w and
# from the odometry with w = 0.3 (the paper's formula), so 0.3 m of the 1 m stays in the
# estimate: the drone flies 0.3 m below where it believes, passes the door and ends within
# 0.5 m of the goal (the radius allows that 0.3 m).
name: faults_door_drift_fusion
description: the paper's blocked-door drift (odometry z 1 m too high) with the height fusion on; passes the door and arrives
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
localization: {mode: drift, height_fusion: true}
faults:
  odometry_z_drift: [{start_s: 2.0, end_s: 12.0, rate_mps: 0.1}]
criteria:
  goal_radius_m: 0.5
  no_collision: true
  time_limit_s: 90
