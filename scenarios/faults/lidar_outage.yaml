# Fault: the OS0-32 gives no frame for 2 s mid-flight (wall_lateral's flight). The navigator's
# scan timeout (planner.scan_timeout_s, 0.5 s) makes it hover until frames return; then it
# flies on (docs/hardening.md, "Faults").
name: faults_lidar_outage
description: LiDAR outage of 2 s mid-flight (wall_lateral); hover while stale, then resume
seed: 1
time_limit_s: 60
sensors:
  lidar:
    faults:
      outages: [{start_s: 8.0, end_s: 10.0}]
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
