# Fault: for 3 s every navigator cycle overruns T: its command reaches the drone 2 periods late
# and the cycle between is skipped (the previous command held), in simulated time.
name: faults_planner_overrun
description: navigator cycles overrun T for 3 s mid-flight (commands 2 periods late, every other cycle skipped)
seed: 1
time_limit_s: 60
faults:
  planner_overruns: [{start_s: 7.5, end_s: 10.5, late_cycles: 2}]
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
