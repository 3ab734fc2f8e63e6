# The paper's first FASTER comparison scene ("Comparison with FASTER"): six cylinders spread
# around the 6 x 6 x 6 m Drone Arena, crossed corner to corner at the Table's v_max (0.3 m/s),
# with LiDAR odometry (drifting, corrected by the height fusion) as in the paper, where both
# planners used F-LOAM. The paper's DWA-3D rows: 21.6 s, 5.4 m, 0.25 m/s and 27.2 s, 5.8 m,
# 0.21 m/s. Cylinders: radius 0.2 m, 2.5 m tall, at least 1.3 m apart (surface to surface).
# Two values the paper leaves open, taken from its text (docs/decisions.md "The FASTER scenes"):
# - r_search 1 m, the low end of the Table's 1-1.5 m: the paper calls the scene "the narrow gaps
#   left between a set of six cylinders", and "Lower r_search values allow passing through
#   narrower gaps" (Discussion), as in narrow_gaps.yaml. With 1.5 m the beam holds the cylinders
#   1.3 m apart as blocking and the drone creeps: 48-62 s at 0.10-0.13 m/s over seeds 1-5.
# - The global plan is recomputed when the path ahead becomes invalid: the paper's architecture
#   plans "to address the challenges posed by frequent recomputations in partially observed
#   ... environments" (Introduction), flies the FASTER scenes on its field set-up (F-LOAM), and
#   names "replan disabled" as the narrow gaps scene's exception.
# Seeds 1-5 at 3bbdcc8: 21.3-21.9 s, 6.09-6.27 m, 0.28-0.29 m/s, all arrive.
name: faster_six_cylinders
description: FASTER comparison scene 1, six cylinders spread around the arena (lateral preset, size-aware RRT*, drifting odometry with height fusion)
seed: 1
time_limit_s: 90
world:
  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 6]}
  obstacles:
    - {name: c1, type: cylinder, pos_W: [-1.3, -1.0, 1.25], radius_m: 0.2, height_m: 2.5}
    - {name: c2, type: cylinder, pos_W: [-1.1, 0.9, 1.25], radius_m: 0.2, height_m: 2.5}
    - {name: c3, type: cylinder, pos_W: [0.0, -0.3, 1.25], radius_m: 0.2, height_m: 2.5}
    - {name: c4, type: cylinder, pos_W: [0.2, 1.8, 1.25], radius_m: 0.2, height_m: 2.5}
    - {name: c5, type: cylinder, pos_W: [1.3, 0.5, 1.25], radius_m: 0.2, height_m: 2.5}
    - {name: c6, type: cylinder, pos_W: [1.2, -1.7, 1.25], radius_m: 0.2, height_m: 2.5}
start: {pos_W: [-2.4, -2.0, 1], yaw_rad: 0.6}
mission: {goal_W: [2.3, 1.3, 1]}
planner:
  global: {variant: rrt_star_size_aware, max_iterations: 3000, k_height: 5.0}
  replan: when_invalid
dwa: {preset: lateral, r_search_m: 1.0}
localization: {mode: drift, height_fusion: true}
criteria:
  goal_radius_m: 0.3
  no_collision: true
  time_limit_s: 90
