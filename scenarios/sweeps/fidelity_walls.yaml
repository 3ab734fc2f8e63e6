# The fidelity report's wall experiments (docs/fidelity.md): the wall passed over (vertical
# preset) and beside (lateral preset) with each global planner, at the two r_search values the
# paper flew (1 m and 1.5 m, "Wall"), 5 seeds, in the default mode and the paper's exact one
# (dwa.as_published). Regenerate the report with tools/fidelity.sh.
name: fidelity_walls
description: The paper's wall experiments, each planner, r_search 1 and 1.5 m, both modes, 5 seeds
scenarios:
  - ../wall_vertical.yaml
  - ../wall_vertical_rrt_star.yaml
  - ../wall_vertical_rrt_star_size_aware.yaml
  - ../wall_lateral.yaml
  - ../wall_lateral_rrt_star.yaml
  - ../wall_lateral_rrt_star_size_aware.yaml
grid:
  - dwa.as_published: [false, true]
  - dwa.r_search_m: [1.0, 1.5]
seeds: {first: 1, count: 5}
timeout_s: 900
