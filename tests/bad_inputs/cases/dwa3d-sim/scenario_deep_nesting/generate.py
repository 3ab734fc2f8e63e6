import sys
with open(sys.argv[1] + '/scenario.yaml', 'w') as f:
    f.write('name: deep\nworld: ' + '[' * 100000 + '\n')
