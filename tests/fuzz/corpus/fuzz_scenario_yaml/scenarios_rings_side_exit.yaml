# The paper's Rings Scenario, side exit ("Laboratory Experiments", Rings): through a first ring,
# then a 90 deg left turn out through a lateral ring. Each ring is mounted in a floor-to-ceiling
# panel (the gaps between a ring and its square window are far narrower than the drone), so the
# rings are the only way to the goal. Size-aware RRT* with the safety distance reduced to 0.2 m
# (as the paper does, so that paths pass inside the rings), lateral preset, r_search 1 m, plan
# once. Rings: 0.8 m tube-centre radius, 5 cm tube (1.5 m clear opening for the 0.8 m wide
# drone), centred 1.2 m above the floor.
name: rings_side_exit
description: Rings scenario, 90 deg side exit through a lateral ring (size-aware RRT*, 0.2 m safety, lateral preset, r_search 1 m)
seed: 1
time_limit_s: 90
world:
  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 6]}
  obstacles:
    - {name: ring_front, type: ring, pos_W: [-1.2, 0, 1.2], radius_m: 0.8, tube_radius_m: 0.05,
       axis_W: [1, 0, 0], segments: 32}
    # The front ring's panel, in the plane x = -1.2.
    - {name: panel_front_right, type: box, pos_W: [-1.2, -1.925, 3], size_m: [0.1, 2.15, 6]}
    - {name: panel_front_left, type: box, pos_W: [-1.2, 1.925, 3], size_m: [0.1, 2.15, 6]}
    - {name: panel_front_bottom, type: box, pos_W: [-1.2, 0, 0.175], size_m: [0.1, 1.7, 0.35]}
    - {name: panel_front_top, type: box, pos_W: [-1.2, 0, 4.025], size_m: [0.1, 1.7, 3.95]}
    - {name: ring_left, type: ring, pos_W: [0.8, 1.2, 1.2], radius_m: 0.8, tube_radius_m: 0.05,
       axis_W: [0, 1, 0], segments: 32}
    # The lateral ring's panel, in the plane y = 1.2, from the front panel to the arena's +x wall.
    - {name: panel_left_back, type: box, pos_W: [-0.6, 1.2, 3], size_m: [1.1, 0.1, 6]}
    - {name: panel_left_fore, type: box, pos_W: [2.325, 1.2, 3], size_m: [1.35, 0.1, 6]}
    - {name: panel_left_bottom, type: box, pos_W: [0.8, 1.2, 0.175], size_m: [1.7, 0.1, 0.35]}
    - {name: panel_left_top, type: box, pos_W: [0.8, 1.2, 4.025], size_m: [1.7, 0.1, 3.95]}
start: {pos_W: [-2.4, 0, 1.2], yaw_rad: 0}
mission: {goal_W: [0.8, 2.4, 1.2]}
planner:
  global: {variant: rrt_star_size_aware, max_iterations: 3000, safety_distance_m: 0.2}
  replan: never
dwa: {preset: lateral, r_search_m: 1.0}
criteria:
  goal_radius_m: 0.3
  no_collision: true
  time_limit_s: 90
  avoidance: [{obstacle: ring_front, side: through}, {obstacle: ring_left, side: through}]
