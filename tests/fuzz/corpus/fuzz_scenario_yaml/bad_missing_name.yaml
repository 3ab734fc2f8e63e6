# expect: 2 name
world: #<
  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 6]}
start: {pos_W: [-2, 0, 1]}
mission: {goal_W: [2, 0, 1]}
