name: s
scenarios: [../../../../data/batch/tiny.yaml]
a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
