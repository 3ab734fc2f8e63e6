# Fault: the downward rangefinder repeats one reading from t = 2 s to the end of the flight.
# The navigator uses it only to free unknown voxels below the drone.
name: faults_rangefinder_stuck
description: the downward rangefinder stuck (one reading repeated) for most of the flight
seed: 1
time_limit_s: 60
faults:
  rangefinder_stuck: [{start_s: 2.0, end_s: 60.0}]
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
