# expect: 2 (document)
- name: bad #<
- seed: 1
