name: bad
world:
  arena: {type: box, min_W: [-400, -1, 0], max_W: [-398, 1, 2]}
  obstacles:
    - {name: wall, type: box, pos_W: [-399, 0.8, 1.8], size_m: [0.1, 0.1, 0.1]}
start: {pos_W: [-399.5, 0, 1]}
mission: {goal_W: [-398.5, 0, 1]}
planner:
  map: {resolution_m: 0.01}
