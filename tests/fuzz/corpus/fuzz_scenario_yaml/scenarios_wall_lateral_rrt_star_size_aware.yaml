# The paper's Wall Scenario ("Laboratory Experiments"): the 6 x 6 x 6 m Unizar Drone Arena, a
# wall 1 m high x 1.5 m long x 0.3 m wide between start and goal, rrt_star_size_aware global plan made once (no
# replanning), with k_height 5 so that the global path prefers the goal's height as the lateral
# preset does (the paper: the global planner's preference mirrors the local one's).
# Lateral preset (K_psi 0.2, K_z 0.8): the heading may change, so DWA-3D passes beside the wall.
name: wall_lateral_rrt_star_size_aware
description: Wall scenario, rrt_star_size_aware global planner (plan once), lateral avoidance preset (K_psi 0.2 / K_z 0.8)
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
  global: {variant: rrt_star_size_aware, max_iterations: 3000, k_height: 5.0}
  replan: never
dwa: {preset: lateral}
criteria:
  goal_radius_m: 0.3
  no_collision: true
  time_limit_s: 60
  avoidance: [{obstacle: wall, side: beside}]
