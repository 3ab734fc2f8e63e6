# expect: 7: grid.0.time_limit_s: 'time_limit_s' is set twice
name: key_twice
scenarios: [../tiny.yaml]
set:
  time_limit_s: 5
grid:
  - time_limit_s: [3, 4]
