# Moving obstacles crossing the drone's path: the paper's robot (a 0.25 m cylinder, 1.6 m tall)
# and a 0.5 m box of its height, from either side, at 0.3, 0.4 and 0.5 m/s, starting when the
# drone moves (as in moving_obstacle_continue.yaml, whose scene this is), over 20 seeds with the
# LiDAR's range noise on. A demanding user's question: does the drone ever get hit?
#   dwa3d-sim sweep scenarios/sweeps/crossing_obstacles.yaml --out runs/crossing -j 2
# (240 runs, 4.5 min.) DWA-3D sees the obstacle only as it is mapped: at 78da8ce, without the
# motion prediction (`--set dwa.predict_motion=false`), every run at 0.3 m/s was hit. With it, all
# 240 fly without contact: 236 arrive, 4 (the box at 0.4 m/s) end stuck facing the arena's wall.
# Results and what the drone does: docs/decisions.md, "Moving obstacles".
name: crossing_obstacles
description: A box or a cylinder crosses the path from either side at 0.3-0.5 m/s, 20 noisy seeds
scenarios:
  - ../moving_obstacle_continue.yaml
set:
  sensors.lidar.faults.range_noise: true
grid:
  - world.moving_obstacles.0:
      - {name: robot, shape: cylinder, radius_m: 0.25, height_m: 1.6, speed_mps: 0.3,
         waypoints_W: [[0.6, -2.6, 0.8], [0.6, 2.6, 0.8]], start: drone_moves, stop: arrival}
      - {name: robot, shape: cylinder, radius_m: 0.25, height_m: 1.6, speed_mps: 0.3,
         waypoints_W: [[0.6, 2.6, 0.8], [0.6, -2.6, 0.8]], start: drone_moves, stop: arrival}
      - {name: robot, shape: box, size_m: [0.5, 0.5, 1.6], speed_mps: 0.3,
         waypoints_W: [[0.6, -2.6, 0.8], [0.6, 2.6, 0.8]], start: drone_moves, stop: arrival}
      - {name: robot, shape: box, size_m: [0.5, 0.5, 1.6], speed_mps: 0.3,
         waypoints_W: [[0.6, 2.6, 0.8], [0.6, -2.6, 0.8]], start: drone_moves, stop: arrival}
  - world.moving_obstacles.robot.speed_mps: [0.3, 0.4, 0.5]
seeds: {first: 1, count: 20}
timeout_s: 300
