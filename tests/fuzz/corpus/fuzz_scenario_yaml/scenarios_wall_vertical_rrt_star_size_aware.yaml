# The paper's Wall Scenario ("Laboratory Experiments"): the 6 x 6 x 6 m Unizar Drone Arena, a
# wall 1 m high x 1.5 m long x 0.3 m wide between start and goal, rrt_star_size_aware global plan made once
# (no replanning; k_height 0: the shortest path, over the wall with the 0.5 m safety distance).
# Vertical preset (K_psi 0.8, K_z 0.2): keeping the heading wins, so DWA-3D flies over.
name: wall_vertical_rrt_star_size_aware
description: Wall scenario, rrt_star_size_aware global planner (plan once), vertical avoidance preset (K_psi 0.8 / K_z 0.2)
seed: 1
time_limit_s: 60
world:
  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 6]}
  obstacles:
    # Length along its local x, turned to lie across the start-goal line (W's y).
    - {name: wall, type: wall, pos_W: [0, 0, 0], yaw_rad: 1.5707963267948966,
       length_m: 1.5, thickness_m: 0.3, height_m: 1.0}
start: {pos_W: [-2, 0, 1], yaw_rad: 0}
mission: {goal_W: [2, 0, 1]}
planner:
  global: {variant: rrt_star_size_aware, max_iterations: 3000}
  replan: never
dwa: {preset: vertical}
criteria:
  goal_radius_m: 0.3
  no_collision: true
  time_limit_s: 60
  avoidance: [{obstacle: wall, side: over}]
