name: faults_late_cycles_zero
mission: {goal_W: [2, 0, 1]}
faults:
  planner_overruns: [{start_s: 1, end_s: 2, late_cycles: 0}]
