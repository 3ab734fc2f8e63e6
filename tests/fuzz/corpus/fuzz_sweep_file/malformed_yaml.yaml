# expect: 5: (yaml):
name: malformed_yaml
scenarios: [../tiny.yaml]
grid:
  - {dwa.k_psi: [0.2, 0.3}
