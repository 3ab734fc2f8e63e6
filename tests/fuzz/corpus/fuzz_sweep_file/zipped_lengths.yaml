# expect: 7: grid.0.dwa.k_z: zipped with dwa.k_psi
name: zipped_lengths
scenarios: [../tiny.yaml]
grid:
  # zipped keys need as many values each
  - dwa.k_psi: [0.2, 0.3, 0.4]
    dwa.k_z: [0.8, 0.7]
