import sys
with open(sys.argv[1] + '/scenario.yaml', 'w') as f:
    f.write('name: many\nworld:\n  arena: {type: box, min_W: [-21, -21, 0], max_W: [21, 21, 4]}\n  obstacles:\n')
    for i in range(4000):
        f.write('  - {name: r%d, type: ring, pos_W: [%.1f, %.1f, 3.8], radius_m: 0.1, tube_radius_m: 0.02, axis_W: [0, 0, 1], segments: 6}\n' % (i, -19.8 + 0.4 * (i // 100), -19.8 + 0.4 * (i % 100)))
    f.write('start: {pos_W: [0, 0, 1]}\nmission: {goal_W: [2, 0, 1]}\n')
