# expect: 6: grid.0.dwa.k_psi.1: ../tiny.yaml does not accept it: dwa.k_psi
name: rejected_value
scenarios: [../tiny.yaml]
grid:
  - dwa.k_psi: [0.2,
                1.5]
    dwa.k_z: [0.8, -0.5]
