import sys
with open(sys.argv[1] + '/huge.yaml', 'wb') as f:
    f.truncate(1 << 30)
