name: s
scenarios: [/dev/zero]
