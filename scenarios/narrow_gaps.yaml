# The paper's Narrow Gaps Scenario ("Laboratory Experiments"): sparse columns in the 6 x 6 x 6 m
# arena leaving 1.3 m gaps (about 25 cm per side of the 0.8 m wide drone), v_max_x_mps 0.75 m/s.
# Size-aware RRT* (0.5 m safety distance) with k_height 5 (the global preference follows the
# lateral preset's). The global path is planned once at the start (no replanning) while `hidden`
# is occluded by the middle column of the first row, so DWA-3D must dodge it when it appears,
# then thread the second row's gaps. Columns: radius 0.2 m, 2.5 m tall. r_search 1 m, the low end
# of the Table's 1-1.5 m ("lower r_search values allow passing through narrower gaps"): with
# 1.5 m the beam sees the first row's columns from the start and hovering is DWA-3D's best choice.
name: narrow_gaps
description: Narrow gaps (1.3 m) between sparse columns, one hidden from the start; plan once, v_max_x_mps 0.75 m/s
seed: 1
time_limit_s: 60
world:
  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 6]}
  obstacles:
    - {name: a_right, type: cylinder, pos_W: [-1.0, -1.7, 1.25], radius_m: 0.2, height_m: 2.5}
    - {name: a_middle, type: cylinder, pos_W: [-1.0, 0, 1.25], radius_m: 0.2, height_m: 2.5}
    - {name: a_left, type: cylinder, pos_W: [-1.0, 1.7, 1.25], radius_m: 0.2, height_m: 2.5}
    # Directly behind a_middle as seen from the start, and 1.28 m from b_right's surface (at
    # x = 0.4 it left a 0.91 m diagonal passage, far below the paper's 1.25 m).
    - {name: hidden, type: cylinder, pos_W: [-0.05, 0, 1.25], radius_m: 0.2, height_m: 2.5}
    - {name: b_far_right, type: cylinder, pos_W: [1.4, -2.55, 1.25], radius_m: 0.2, height_m: 2.5}
    - {name: b_right, type: cylinder, pos_W: [1.4, -0.85, 1.25], radius_m: 0.2, height_m: 2.5}
    - {name: b_left, type: cylinder, pos_W: [1.4, 0.85, 1.25], radius_m: 0.2, height_m: 2.5}
    - {name: b_far_left, type: cylinder, pos_W: [1.4, 2.55, 1.25], radius_m: 0.2, height_m: 2.5}
start: {pos_W: [-2.4, 0, 1], yaw_rad: 0}
mission: {goal_W: [2.4, 0, 1]}
planner:
  global: {variant: rrt_star_size_aware, max_iterations: 3000, k_height: 5.0}
  replan: never
dwa: {preset: lateral, v_max_x_mps: 0.75, r_search_m: 1.0}
criteria:
  goal_radius_m: 0.3
  no_collision: true
  time_limit_s: 60
  avoidance: [{obstacle: hidden, side: beside}]
