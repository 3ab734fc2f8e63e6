# expect: 4: seeds.count: must be in [1, 10000]
name: bad_seeds
scenarios: [../tiny.yaml]
seeds: {first: 1, count: 0}
