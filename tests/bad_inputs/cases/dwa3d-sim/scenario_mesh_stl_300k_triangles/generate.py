import struct, sys
d = sys.argv[1]
with open(d + '/m.stl', 'wb') as f:
    f.write(b' ' * 80 + struct.pack('<I', 300000))
    f.truncate(15000084)
with open(d + '/scenario.yaml', 'w') as f:
    f.write('name: bad\nworld:\n  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 6]}\n  obstacles:\n    - {name: wall, type: wall, pos_W: [0, 0, 0], length_m: 1.5, thickness_m: 0.3, height_m: 1}\n    - {name: m, type: mesh, pos_W: [1, 1, 1], file: m.stl}\nstart: {pos_W: [-2, 0, 1]}\nmission: {goal_W: [2, 0, 1]}\n')
