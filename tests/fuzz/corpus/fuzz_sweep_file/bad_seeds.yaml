# expect: 4: seeds.count: must be in [1, 1e6]
name: bad_seeds
scenarios: [../tiny.yaml]
seeds: {first: 1, count: 0}
