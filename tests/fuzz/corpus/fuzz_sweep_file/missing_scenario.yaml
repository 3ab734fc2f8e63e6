# expect: 5: scenarios.1: ../no_such_scene.yaml: no such file
name: missing_scenario
scenarios:
  - ../tiny.yaml
  - ../no_such_scene.yaml
