name: bad
world:
  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 6]}
  obstacles:
    - {name: wall, type: wall, pos_W: [0, 0, 0], length_m: 1.5, thickness_m: 0.3, height_m: 1}
  cameras:
    - {name: eye, pos_W: [0, -4, 3], lookat_W: [0, 0, 1], fovy_deg: 180}
start: {pos_W: [-2, 0, 1]}
mission: {goal_W: [2, 0, 1]}
