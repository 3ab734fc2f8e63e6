# The paper's Rings Scenario, straight pass-through ("Laboratory Experiments", Rings): two
# parallel rings across the start-goal line in the 6 x 6 x 6 m arena. Size-aware RRT* with the
# safety distance reduced to 0.2 m (as the paper does, so that paths pass inside the rings),
# lateral preset, r_search 1 m, plan once.
# Rings: 0.8 m tube-centre radius, 5 cm tube (1.5 m clear opening for the 0.8 m wide drone),
# centred 1.2 m above the floor.
name: rings_pass_through
description: Rings scenario, straight pass-through two parallel rings (size-aware RRT*, 0.2 m safety, lateral preset, r_search 1 m)
seed: 1
time_limit_s: 60
world:
  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 6]}
  obstacles:
    - {name: ring_1, type: ring, pos_W: [-0.8, 0, 1.2], radius_m: 0.8, tube_radius_m: 0.05,
       axis_W: [1, 0, 0], segments: 32}
    - {name: ring_2, type: ring, pos_W: [0.8, 0, 1.2], radius_m: 0.8, tube_radius_m: 0.05,
       axis_W: [1, 0, 0], segments: 32}
start: {pos_W: [-2.4, 0, 1.2], yaw_rad: 0}
mission: {goal_W: [2.4, 0, 1.2]}
planner:
  global: {variant: rrt_star_size_aware, max_iterations: 3000, safety_distance_m: 0.2}
  replan: never
dwa: {preset: lateral, r_search_m: 1.0}
criteria:
  goal_radius_m: 0.3
  no_collision: true
  time_limit_s: 60
  avoidance: [{obstacle: ring_1, side: through}, {obstacle: ring_2, side: through}]
