# A short hop for the sweep tests (a few seconds of wall clock per run): 1.2 m across an empty
# 3 x 3 x 3 m arena, naive global plan, with a post beside the line so that the avoidance column
# has something to report. Its time limit is swept by the tests to get passes and failures.
name: tiny
description: Sweep tests, a 1.2 m hop past a post
seed: 1
time_limit_s: 10
world:
  arena: {type: box, min_W: [-1.5, -1.5, 0], max_W: [1.5, 1.5, 3]}
  obstacles:
    - {name: post, type: cylinder, pos_W: [0, 0.9, 1], radius_m: 0.1, height_m: 2}
start: {pos_W: [-0.6, 0, 1], yaw_rad: 0}
mission: {goal_W: [0.6, 0, 1]}
planner:
  global: {variant: naive}
  replan: never
dwa: {preset: lateral}
criteria:
  goal_radius_m: 0.3
  no_collision: true
  time_limit_s: 10
  avoidance: [{obstacle: post, side: beside}]
