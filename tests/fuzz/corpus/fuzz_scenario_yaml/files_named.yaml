name: files
world:
  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 3]}
  obstacles:
    - {name: m, type: mesh, pos_W: [1, 1, 1], file: cube.stl, scale: [1, 2, 1]}
  mjcf_include: extra.xml
sensors:
  lidar: {beam_metadata: os0-32.json}
mission: {goal_W: [2, 0, 1]}
#--set
world.obstacles.m.scale=[1, 1, 1]
sensors.lidar.beam_metadata=os0-32.json
