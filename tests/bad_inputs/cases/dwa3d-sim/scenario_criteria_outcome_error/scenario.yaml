name: criteria_outcome_error
mission: {goal_W: [2, 0, 1]}
criteria:
  outcome: error
