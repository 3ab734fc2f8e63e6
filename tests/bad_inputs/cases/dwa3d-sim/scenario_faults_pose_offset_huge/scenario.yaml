# A pose jump of 1e300 m: a typo, not a fault worth flying.
name: faults_pose_offset_huge
mission: {goal_W: [2, 0, 1]}
faults:
  pose: [{start_s: 1, end_s: 2, offset_W: [1e300, 0, 0]}]
