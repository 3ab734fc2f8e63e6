# 6 runs of the wall map (wall_lateral only) for a throughput measurement:
#   time build/bin/dwa3d-sim sweep scenarios/sweeps/throughput_subset.yaml --out runs/tp -j N
name: throughput_subset
scenarios: [../tiny.yaml]
grid:
  - {dwa.k_psi: [0.2, 0.5, 0.8], dwa.k_z: [0.8, 0.5, 0.2]}
  - dwa.r_search_m: [1.0, 1.5]
seeds: [1]
timeout_s: 300
