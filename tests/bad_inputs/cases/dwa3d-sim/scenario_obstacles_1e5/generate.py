import sys
with open(sys.argv[1] + '/scenario.yaml', 'w') as f:
    f.write('name: many\nworld:\n  obstacles:\n    - &o {name: b, type: box, pos_W: [1, 1, 1], size_m: [0.1, 0.1, 0.1]}\n')
    f.write('    - *o\n' * 99999)
    f.write('mission: {goal_W: [2, 0, 1]}\n')
