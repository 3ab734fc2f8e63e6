import sys
with open(sys.argv[1] + '/big.yaml', 'w') as f:
    f.write('name: big\nflows:\n')
    line = '  - [1, 2, 3, 4, 5, 6, 7, 8]\n'
    f.write(line * (50 * 1024 * 1024 // len(line)))
