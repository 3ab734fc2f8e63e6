# expect: 4 world.arena.max_W
name: bad
world:
  arena: {type: box, min_W: [3, -3, 0], max_W: [-3, 3, 6]} #<
start: {pos_W: [0, 0, 1]}
mission: {goal_W: [0, 0, 2]}
