# A pose jump of 1 km: a typo, not a fault worth flying (finite, under the 1e6 cap on every number).
name: faults_pose_offset_huge
mission: {goal_W: [2, 0, 1]}
faults:
  pose: [{start_s: 1, end_s: 2, offset_W: [1000, 0, 0]}]
