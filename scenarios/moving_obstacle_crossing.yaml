# A moving obstacle that crosses the drone's path as the drone gets there: the paper's robot (a
# 0.25 m cylinder, 1.6 m tall) starts 2.6 m to the right of the path when the drone moves and
# crosses it 3 m ahead at 0.3 m/s, in moving_obstacle_continue.yaml's arena, with the LiDAR's
# range noise on (scenarios/sweeps/crossing_obstacles.yaml's first case). DWA-3D sees obstacles
# only as mapped: without the motion prediction (`--set dwa.predict_motion=false`, or as
# published) the robot runs into the drone from the side (all 80 runs at 0.3 m/s of the sweep).
# With it (the navigator's MotionTracker, docs/decisions.md "Moving obstacles"), a command that
# could not brake clear of the robot's predicted track is not admissible. Seed 1: the drone turns
# away from the mapped robot (left, the way the robot goes) at 8 s; when no command can stop
# clear of it, it flies the one that keeps farthest from it (state `evading`, 8.9-11.8 s, a loop
# to the left), then passes behind it: the goal at 24.3 s, never nearer the robot than 0.75 m.
name: moving_obstacle_crossing
description: The paper's robot crosses 3 m ahead at 0.3 m/s as the drone arrives; tracked and predicted, it is evaded and passed behind (lateral preset, range noise)
seed: 1
time_limit_s: 60
world:
  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 6]}
  moving_obstacles:
    - {name: robot, shape: cylinder, radius_m: 0.25, height_m: 1.6,
       waypoints_W: [[0.6, -2.6, 0.8], [0.6, 2.6, 0.8]], speed_mps: 0.3,
       start: drone_moves, stop: arrival}
start: {pos_W: [-2.4, 0, 1], yaw_rad: 0}
mission: {goal_W: [2.4, 0, 1]}
planner:
  global: {variant: rrt_star_size_aware, max_iterations: 3000}
  replan: never
dwa: {preset: lateral, r_search_m: 1.5}
sensors:
  lidar:
    faults: {range_noise: true}
criteria:
  goal_radius_m: 0.3
  no_collision: true
  time_limit_s: 60
