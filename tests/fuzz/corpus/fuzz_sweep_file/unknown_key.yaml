# expect: 5: seed: unknown key
name: unknown_key
scenarios: [../tiny.yaml]
# `seeds` is the key; `seed` is a scenario key (set it under set: or grid:).
seed: [1, 2]
