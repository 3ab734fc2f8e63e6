# The fidelity report's other experiments (docs/fidelity.md): rings, narrow gaps, both moving-
# obstacle cases, the field scenes and both FASTER scenes, 5 seeds, in the default mode and the
# paper's exact one (dwa.as_published). Regenerate the report with tools/fidelity.sh.
name: fidelity_scenes
description: The paper's other experiments, both modes, 5 seeds
scenarios:
  - ../rings_pass_through.yaml
  - ../rings_side_exit.yaml
  - ../narrow_gaps.yaml
  - ../moving_obstacle_stop.yaml
  - ../moving_obstacle_continue.yaml
  - ../warehouse.yaml
  - ../gallery.yaml
  - ../tunnel.yaml
  - ../faster_six_cylinders.yaml
  - ../faster_hall.yaml
grid:
  - dwa.as_published: [false, true]
seeds: {first: 1, count: 5}
timeout_s: 900
