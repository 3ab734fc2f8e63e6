name: s
scenarios: [../tiny.yaml]
"bad\nkey": 1
