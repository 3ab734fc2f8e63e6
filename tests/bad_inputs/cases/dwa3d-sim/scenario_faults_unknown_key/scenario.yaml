name: faults_unknown_key
mission: {goal_W: [2, 0, 1]}
faults:
  pose: [{start_s: 1, end_s: 2, offst: [0, 0.5, 0]}]
