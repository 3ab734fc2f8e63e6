# Where does DWA-3D switch from passing beside the paper's wall to passing over it? K_psi (the
# heading weight; K_z = 1 - K_psi, zipped with it) against r_search (the beam's reach), on the
# wall scene with each global planner: 3 scenarios x 7 x 3 points x 1 seed = 63 runs.
#   dwa3d-sim sweep scenarios/sweeps/wall_avoidance_map.yaml --out runs/wall_avoidance_map -j 2
#   python3 tools/sweep_report.py runs/wall_avoidance_map --x dwa.k_psi --y dwa.r_search_m
# The scenes expect `beside` (their lateral preset), so a run that flies over counts as a
# failure; results.csv's avoidance.wall column holds the side flown. dwa.k_psi and dwa.k_z are
# set directly: dwa.preset=... would reset every DWA-3D value.
name: wall_avoidance_map
description: K_psi (K_z = 1 - K_psi) x r_search on the wall scene, each global planner
scenarios:
  - ../tiny.yaml
  - ../wall_lateral_rrt_star.yaml
  - ../wall_lateral_rrt_star_size_aware.yaml
grid:
  - dwa.k_psi: [0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]
    dwa.k_z: [0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2]
  - dwa.r_search_m: [1.0, 1.25, 1.5]
seeds: [1]
timeout_s: 300
