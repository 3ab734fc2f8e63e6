name: s
scenarios: [../../../../data/batch/tiny.yaml]
seeds: [1, -2]
