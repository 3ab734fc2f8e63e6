# The paper's Moving Obstacle experiment ("Laboratory Experiments"): a TurtleBot 2 carrying a
# cylinder waits while the global path is planned, starts once the drone follows its plan and
# crosses the path at 0.3 m/s; here it keeps going to the far side of the arena, and the drone
# tries to avoid it laterally, then finds room behind it. Lateral preset, r_search 1.5 m, size-aware RRT* planned once.
# The robot with its cylinder: 0.25 m radius, 1.6 m tall.
name: moving_obstacle_continue
description: Moving obstacle crosses at 0.3 m/s after the drone starts and keeps going (lateral preset, r_search 1.5 m)
seed: 1
time_limit_s: 60
world:
  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 6]}
  moving_obstacles:
    - {name: robot, shape: cylinder, radius_m: 0.25, height_m: 1.6,
       waypoints_W: [[0.6, -1.6, 0.8], [0.6, 2.4, 0.8]], speed_mps: 0.3,
       start: drone_moves, start_time_s: 0.0, stop: arrival}
start: {pos_W: [-2.4, 0, 1], yaw_rad: 0}
mission: {goal_W: [2.4, 0, 1]}
planner:
  global: {variant: rrt_star_size_aware, max_iterations: 3000}
  replan: never
dwa: {preset: lateral, r_search_m: 1.5}
criteria:
  goal_radius_m: 0.3
  no_collision: true
  time_limit_s: 60
