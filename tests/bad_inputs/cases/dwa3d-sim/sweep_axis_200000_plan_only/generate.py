import os, sys
src = os.path.dirname(os.path.abspath(__file__))
tiny = os.path.normpath(os.path.join(src, '../../../../data/batch/tiny.yaml'))
with open(os.path.join(sys.argv[1], 'sweep.yaml'), 'w') as f:
    f.write('name: s\nscenarios: [%s]\ngrid:\n  - time_limit_s: [' % tiny)
    f.write(','.join(str(1 + i % 9) for i in range(200000)))
    f.write(']\n')
