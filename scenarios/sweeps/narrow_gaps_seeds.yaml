# The narrow gaps scene over 50 seeds with sensor noise on (LiDAR range noise and the downward
# rangefinder's): how often does DWA-3D thread the 1.3 m gaps, and how close does it come?
#   dwa3d-sim sweep scenarios/sweeps/narrow_gaps_seeds.yaml --out runs/narrow_gaps_seeds -j 2
# With the body's volume free (planner.clear_own_volume_occupied, 2026-12-25): 44 arrive, 5
# stuck, 1 out of time, none collides, least clearance 31.5 mm (docs/decisions.md, "DWA-3D's
# limits, measured").
# The path is relative to this file; should the scene move again, a missing file is an exit-2
# error naming the line below.
name: narrow_gaps_seeds
description: Narrow gaps (1.3 m), 50 seeds, LiDAR and rangefinder noise on
scenarios:
  - ../narrow_gaps.yaml
set:
  sensors.lidar.faults.range_noise: true
  sensors.rangefinder.range_noise: true
seeds: {first: 1, count: 50}
timeout_s: 600
