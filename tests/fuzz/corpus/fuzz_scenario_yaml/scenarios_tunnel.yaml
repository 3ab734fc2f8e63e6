# The paper's Somport tunnel inspection ("Field Experiments"), as a gallery 4 m wide and 4.5 m
# high leaving the main tunnel (the junction at x < 1.5, where gusts of 1-3 m/s blow): the floor
# rises 0.4 m over 6 m onto a platform, obstacles stand along the walls (one hidden from the start
# behind the first), a thin wire (3 cm) hangs from the ceiling, dust near the floor gives spurious
# LiDAR returns, and a room with a 2 m door closes the gallery. The drone flies into the room and
# back to the take-off point. Field set-up: LiDAR odometry (drifting, corrected by the paper's
# height fusion, which the slope perturbs), size-aware RRT* replanned when the path ahead becomes
# invalid, lateral preset.
name: tunnel
description: Somport-like gallery, sloping floor, hidden obstacle, thin wire, gusts at the junction, dust, a room behind a door; go and return (drift + height fusion, replanning)
seed: 1
time_limit_s: 300
world:
  arena: {type: tunnel, min_W: [-2, -2, 0], max_W: [16, 2, 4.5]}
  obstacles:
    # Top surface from z = 0 at x = 2 to z = 0.4 at x = 8.
    - {name: slope, type: slope, pos_W: [5, 0, 0.1], size_m: [6.013, 4.0, 0.2], pitch_rad: -0.0666}
    - {name: platform, type: box, pos_W: [12, 0, 0.2], size_m: [8.0, 4.0, 0.4]}
    - {name: cabinet, type: box, pos_W: [3.5, -1.25, 0.8], size_m: [0.8, 1.5, 1.6]}
    - {name: cart, type: box, pos_W: [6.0, 1.2, 1.0], size_m: [0.8, 1.6, 2.0]}
    - {name: hidden, type: box, pos_W: [8.8, -1.2, 1.4], size_m: [0.6, 1.6, 2.0]}
    - {name: wire, type: cylinder, pos_W: [10.8, 0.3, 2.9], radius_m: 0.015, height_m: 3.2}
    - {name: room, type: room, pos_W: [14.0, 0, 0.4], size_m: [3.0, 3.4, 2.6], thickness_m: 0.1,
       door: true, door_side: "-x", door_width_m: 2.0, door_height_m: 2.2}
start: {pos_W: [-1, 0, 1], yaw_rad: 0}
mission: {goals_W: [[14.3, 0, 1.4], [-1, 0, 1]]}
planner:
  global: {variant: rrt_star_size_aware, max_iterations: 3000, k_height: 5.0}
  replan: when_invalid
dwa: {preset: lateral}
sensors:
  lidar:
    faults:
      range_noise: true
      dust:
        - {min_W: [-2, -2, 0], max_W: [8, 2, 0.35], extinction_per_m: 0.5}
        - {min_W: [8, -2, 0.4], max_W: [16, 2, 0.75], extinction_per_m: 0.5}
  rangefinder: {range_noise: true}
wind:
  random: {enabled: true, speed_min_mps: 1.0, speed_max_mps: 3.0}
  region: {enabled: true, min_W: [-2, -2, 0], max_W: [1.5, 2, 4.5]}
localization: {mode: drift, height_fusion: true}
criteria:
  goal_radius_m: 0.3
  no_collision: true
  time_limit_s: 300
  avoidance: [{obstacle: wire, side: beside}]
