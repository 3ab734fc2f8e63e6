name: small_grid
description: two axes and two seeds over tiny
scenarios: [../tiny.yaml, tiny.yaml]
set: {time_limit_s: 8, dwa.r_search_m: 1.25}
grid:
  - {dwa.k_psi: [0.2, 0.5], dwa.k_z: [0.8, 0.5]}
  - world.obstacles.post.radius_m: [0.1, 0.15]
seeds: {first: 3, count: 2}
timeout_s: 60
