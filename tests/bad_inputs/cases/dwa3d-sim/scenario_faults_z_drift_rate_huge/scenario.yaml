name: faults_z_drift_rate_huge
mission: {goal_W: [2, 0, 1]}
faults:
  odometry_z_drift: [{start_s: 1, end_s: 2, rate_mps: 5}]
