name: x
"bad\nkey": 1
mission: {goal_W: [1, 0, 1]}
