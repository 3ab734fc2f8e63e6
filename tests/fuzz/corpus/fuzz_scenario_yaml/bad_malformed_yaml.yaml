# expect: 5 (yaml)
name: bad
world:
  arena: {type: box
  obstacles: [ #<
