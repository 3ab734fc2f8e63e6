name: a/b
scenarios: [../../../../data/batch/tiny.yaml]
