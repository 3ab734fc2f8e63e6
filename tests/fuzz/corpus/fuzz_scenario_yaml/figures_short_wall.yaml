# A short Wall Scenario for the figures test (tests/figures/): the paper's wall (1 m high x 1.5 m
# long x 0.3 m wide) across the start-goal line, as in scenarios/wall_vertical.yaml, but in a
# smaller arena (5 x 4 x 3 m) and with the goal 1.2 m past the wall, so that the closed-loop run
# takes a few seconds of wall clock. The start keeps wall_vertical's 2 m to the wall: started much
# nearer (about 1.3 m), DWA-3D stalls in front of it. Naive global plan, no replanning, vertical
# preset (K_psi 0.8, K_z 0.2): DWA-3D flies over the wall.
name: short_wall
description: Figures test, a short hop over the paper's wall (vertical preset)
seed: 1
time_limit_s: 20
world:
  arena: {type: box, min_W: [-3, -2, 0], max_W: [2, 2, 3]}
  obstacles:
    - {name: wall, type: wall, pos_W: [0, 0, 0], yaw_rad: 1.5707963267948966,
       length_m: 1.5, thickness_m: 0.3, height_m: 1.0}
start: {pos_W: [-2, 0, 1], yaw_rad: 0}
mission: {goal_W: [1.2, 0, 1]}
planner:
  global: {variant: naive}
  replan: never
dwa: {preset: vertical}
criteria:
  goal_radius_m: 0.3
  no_collision: true
  time_limit_s: 20
  avoidance: [{obstacle: wall, side: over}]
