# The paper's Warehouse Scenario ("Field Experiments"): a 16 x 8 x 5 m warehouse. A stack of
# pallets across its whole width blocks the forward motion and must be flown over; behind it,
# shelving leaves a 1.3 m gap off the centre line, with a crate hidden behind it. Most obstacles
# are hidden at the start. Field set-up: LiDAR odometry (drifting, corrected by the height
# fusion), size-aware RRT* replanned when the path ahead becomes invalid, lateral preset,
# v_max_x_mps 0.3 m/s.
# r_search 1 m, the low end of the Table's 1-1.5 m, which the paper leaves open for this scene:
# the 1.3 m gap is the scene's narrow passage, and "Lower r_search values allow passing through
# narrower gaps" (Discussion), as in faster_six_cylinders.yaml and narrow_gaps.yaml, whose
# cylinders stand as far apart. With 1.5 m two of seeds 1-5 ended stuck (seed 4 halted 0.5 m
# before the shelving's face, seed 5 never crossed the stack); with 1 m all five arrive, at
# 44.2-45.7 s (docs/decisions.md "The warehouse's gap").
name: warehouse
description: Warehouse, fly over a full-width stack, then through a 1.3 m gap in the shelving (drift + height fusion, replanning)
seed: 1
time_limit_s: 150
world:
  arena: {type: box, min_W: [-1, -4, 0], max_W: [15, 4, 5]}
  obstacles:
    - {name: stack, type: box, pos_W: [4, 0, 0.65], size_m: [1.0, 8.0, 1.3]}
    - {name: shelf_right, type: box, pos_W: [9, -2.2, 1.5], size_m: [1.0, 3.0, 3.0]}
    - {name: shelf_left, type: box, pos_W: [9, 2.15, 1.5], size_m: [1.0, 3.1, 3.0]}
    - {name: crate, type: box, pos_W: [11.2, 1.0, 0.9], size_m: [0.6, 0.6, 1.8]}
start: {pos_W: [0, 0, 1], yaw_rad: 0}
mission: {goal_W: [13, 0, 1]}
planner:
  global: {variant: rrt_star_size_aware, max_iterations: 3000, k_height: 5.0}
  replan: when_invalid
dwa: {preset: lateral, r_search_m: 1.0}
localization: {mode: drift, height_fusion: true}
criteria:
  goal_radius_m: 0.3
  no_collision: true
  time_limit_s: 150
  avoidance:
    - {obstacle: stack, side: over}
    - {obstacle: crate, side: beside}
