# The paper's second FASTER comparison scene ("Comparison with FASTER"): an 11 m route through a
# hall with two cylinders to pass beside, a fallen pipe across the hall to fly over, a pipe
# across it to fly under, and three more cylinders to pass beside; Table v_max (0.3 m/s); LiDAR
# odometry (drifting, corrected by the height fusion) as in the paper, where both planners used
# F-LOAM. The paper's DWA-3D rows: 49 s, 12.5 m, 0.26 m/s and 50 s, 12.7 m, 0.25 m/s.
# The hall: 14 x 5 x 4 m. Cylinders: radius 0.2 m, 2.5 m tall. Fallen pipe: radius 0.5 m on the
# floor (its top at the flight height, 1 m). High pipe: radius 0.15 m, its bottom 1.35 m up.
# The global plan is recomputed when the path ahead becomes invalid, as in
# faster_six_cylinders.yaml (the paper's architecture, "frequent recomputations in partially
# observed ... environments"): planned once from the start, the path crossed the fallen pipe at
# 1.3-1.4 m, planned before its top was seen, and the drone wandered across the hall looking for
# a way at that height, then halted 18 s under the high pipe (docs/decisions.md "The FASTER
# scenes"). r_search is the Table's 1.5 m (1 m: 3 of 5 seeds arrive).
# Seeds 1-5: all arrive in 54.9-68.0 s over 14.7-18.9 m at 0.23-0.26 m/s (seed 5 over the high
# pipe, not under it).
name: faster_hall
description: FASTER comparison scene 2, an 11 m hall with cylinders, a fallen pipe to fly over and a pipe to fly under (lateral preset, size-aware RRT*, drifting odometry with height fusion)
seed: 1
time_limit_s: 150
world:
  arena: {type: box, min_W: [-1, -2.5, 0], max_W: [13, 2.5, 4]}
  obstacles:
    - {name: cyl_1, type: cylinder, pos_W: [2.0, 0.5, 1.25], radius_m: 0.2, height_m: 2.5}
    - {name: cyl_2, type: cylinder, pos_W: [3.6, -0.5, 1.25], radius_m: 0.2, height_m: 2.5}
    - {name: fallen_pipe, type: pipe, from_W: [5.5, -2.5, 0.5], to_W: [5.5, 2.5, 0.5], radius_m: 0.5}
    - {name: high_pipe, type: pipe, from_W: [7.5, -2.5, 1.5], to_W: [7.5, 2.5, 1.5], radius_m: 0.15}
    - {name: cyl_3, type: cylinder, pos_W: [9.2, 0.6, 1.25], radius_m: 0.2, height_m: 2.5}
    - {name: cyl_4, type: cylinder, pos_W: [10.2, -0.7, 1.25], radius_m: 0.2, height_m: 2.5}
    - {name: cyl_5, type: cylinder, pos_W: [11.1, 0.6, 1.25], radius_m: 0.2, height_m: 2.5}
start: {pos_W: [0, 0, 1], yaw_rad: 0}
mission: {goal_W: [12, 0, 1]}
planner:
  global: {variant: rrt_star_size_aware, max_iterations: 3000, k_height: 5.0}
  replan: when_invalid
dwa: {preset: lateral}
localization: {mode: drift, height_fusion: true}
criteria:
  goal_radius_m: 0.3
  no_collision: true
  time_limit_s: 150
  avoidance:
    - {obstacle: cyl_1, side: beside}
    - {obstacle: cyl_2, side: beside}
    - {obstacle: fallen_pipe, side: over}
    - {obstacle: high_pipe, side: under}
    - {obstacle: cyl_3, side: beside}
    - {obstacle: cyl_4, side: beside}
    - {obstacle: cyl_5, side: beside}
