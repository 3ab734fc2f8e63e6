# expect: 4: grid: expected a list of axes
name: not_a_list
scenarios: [../tiny.yaml]
grid: {dwa.k_psi: [0.2]}
