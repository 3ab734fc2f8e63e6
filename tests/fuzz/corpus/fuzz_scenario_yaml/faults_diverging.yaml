# The wall scene with diverging_world.xml included: the physics blows up, so the run must end as
# "diverged", keep its partial trajectory and mark the results incomplete (tests/scenarios).
name: diverging
seed: 1
time_limit_s: 20
world:
  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 6]}
  obstacles:
    - {name: wall, type: wall, pos_W: [0, 0, 0], yaw_rad: 1.5707963267948966, length_m: 1.5,
       thickness_m: 0.3, height_m: 1.0}
  mjcf_include: diverging_world.xml
start: {pos_W: [-2, 0, 1], yaw_rad: 0}
mission: {goal_W: [2, 0, 1]}
dwa: {preset: lateral}
