name: s
scenarios: [../../../../data/batch/tiny.yaml]
seeds: {first: 1, count: 1000000}
