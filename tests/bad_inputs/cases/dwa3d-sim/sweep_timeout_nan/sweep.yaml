name: s
scenarios: [../../../../data/batch/tiny.yaml]
timeout_s: .nan
