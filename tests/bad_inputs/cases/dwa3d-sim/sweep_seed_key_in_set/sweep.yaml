name: s
scenarios: [../../../../data/batch/tiny.yaml]
set:
  seed: 3
