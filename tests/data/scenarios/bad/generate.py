# Regenerates the bad scenario files beside it; line 1 of each: "# expect: <line> <key.path>".
import os
D = os.path.dirname(os.path.abspath(__file__))
ARENA = "  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 6]}\n"
WALL = "    - {name: wall, type: wall, pos_W: [0, 0, 0], length_m: 1.5, thickness_m: 0.3, height_m: 1}\n"
def base(world_extra="", top_extra="", start="start: {pos_W: [-2, 0, 1]}\n", mission="mission: {goal_W: [2, 0, 1]}\n", name="name: bad\n"):
    return name + top_extra + "world:\n" + ARENA + "  obstacles:\n" + WALL + world_extra + start + mission
cases = {
 'unknown_top_key': (base(top_extra="colour: red #<\n"), 'colour'),
 'unknown_obstacle_key': (base(world_extra="    - {name: box1, type: box, pos_W: [1, 1, 1], size_m: [1, 1, 1], colour: red} #<\n"), 'world.obstacles.1.colour'),
 'key_of_other_type': (base(world_extra="    - {name: s, type: sphere, pos_W: [1, 1, 1], radius_m: 0.5, height_m: 1} #<\n"), 'world.obstacles.1.height_m'),
 'wrong_type_number': (base(top_extra="time_limit_s: abc #<\n"), 'time_limit_s'),
 'wrong_type_vector': (base(start="start: {pos_W: [-2, 0]} #<\n"), 'start.pos_W'),
 'wrong_type_bool': (base() + "criteria:\n  no_collision: maybe #<\n", 'criteria.no_collision'),
 'wrong_type_integer': (base(world_extra="    - {name: r, type: ring, pos_W: [1, 1, 1], radius_m: 0.5, tube_radius_m: 0.05, segments: 2.5} #<\n"), 'world.obstacles.1.segments'),
 'wrong_type_section': (base() + "planner: fast #<\n", 'planner'),
 'non_finite_nan': (base(world_extra="    - {name: c, type: cylinder, pos_W: [1, 1, 1], radius_m: .nan, height_m: 1} #<\n"), 'world.obstacles.1.radius_m'),
 'non_finite_inf': (base() + "dwa:\n  v_max_x_mps: .inf #<\n", 'dwa.v_max_x_mps'),
 'negative_radius': (base(world_extra="    - {name: s, type: sphere, pos_W: [1, 1, 1], radius_m: -0.5} #<\n"), 'world.obstacles.1.radius_m'),
 'missing_name': ("world: #<\n" + ARENA + "start: {pos_W: [-2, 0, 1]}\nmission: {goal_W: [2, 0, 1]}\n", 'name'),
 'missing_mission': (base(mission="").replace("name: bad\n", "name: bad #<\n"), 'mission'),
 'missing_obstacle_size': (base(world_extra="    - {name: b, type: box, pos_W: [1, 1, 1]} #<\n"), 'world.obstacles.1.size_m'),
 'missing_mesh_file': (base(world_extra="    - {name: m, type: mesh, pos_W: [1, 1, 1], file: no_such_mesh.stl} #<\n"), 'world.obstacles.1.file'),
 'missing_include_file': (base(world_extra="  mjcf_include: no_such_world.xml #<\n"), 'world.mjcf_include'),
 'malformed_yaml': ("name: bad\nworld:\n  arena: {type: box\n  obstacles: [ #<\n", '(yaml)'),
 'duplicate_obstacle_name': (base(world_extra="    - {name: wall, type: box, pos_W: [1, 1, 1], size_m: [1, 1, 1]} #<\n"), 'world.obstacles.1.name'),
 'duplicate_mover_name': (base(world_extra="  moving_obstacles:\n    - {name: wall, shape: sphere, radius_m: 0.2, waypoints_W: [[0, 1, 0.5], [0, -1, 0.5]]} #<\n"), 'world.moving_obstacles.0.name'),
 'duplicate_key': (base(top_extra="seed: 1\nseed: 2 #<\n"), 'seed'),
 'bad_obstacle_type': (base(world_extra="    - {name: t, type: torus_knot, pos_W: [1, 1, 1]} #<\n"), 'world.obstacles.1.type'),
 'bad_global_variant': (base() + "planner:\n  global: {variant: a_star} #<\n", 'planner.global.variant'),
 'bad_replan_policy': (base() + "planner:\n  replan: sometimes #<\n", 'planner.replan'),
 'bad_preset': (base() + "dwa: {preset: diagonal} #<\n", 'dwa.preset'),
 'dwa_validator': (base() + "dwa:\n  preset: lateral\n  r_search_m: -1 #<\n", 'dwa.r_search_m'),
 'swept_spacing_zero': (base() + "dwa:\n  swept_spacing_m: 0 #<\n", 'dwa.swept_spacing_m'),
 'map_validator': (base() + "planner:\n  map: {resolution_m: 0} #<\n", 'planner.map.resolution_m'),
 'lidar_validator': (base() + "sensors:\n  lidar: #<\n    columns: 777\n", 'sensors.lidar'),
 'controller_rate': (base() + "vehicle: {controller_rate_hz: 0} #<\n", 'vehicle.controller_rate_hz'),
 'start_outside_arena': (base(start="start: {pos_W: [-5, 0, 1]} #<\n"), 'start.pos_W'),
 'goal_outside_arena': (base(mission="mission: {goals_W: [[2, 0, 1], [2, 0, 9]]} #<\n"), 'mission.goals_W'),
 'goal_and_goals': (base(mission="mission: {goal_W: [2, 0, 1], goals_W: [[2, 0, 1]]} #<\n"), 'mission.goals_W'),
 'mover_one_waypoint': (base(world_extra="  moving_obstacles:\n    - {name: robot, shape: cylinder, radius_m: 0.2, height_m: 1, waypoints_W: [[0, 1, 0.5]]} #<\n"), 'world.moving_obstacles.0.waypoints_W'),
 'mover_bad_start': (base(world_extra="  moving_obstacles:\n    - {name: robot, shape: cylinder, radius_m: 0.2, height_m: 1, waypoints_W: [[0, 1, 0.5], [0, -1, 0.5]], start: soon} #<\n"), 'world.moving_obstacles.0.start'),
 'avoidance_unknown_obstacle': (base() + "criteria:\n  avoidance:\n    - {obstacle: tower, side: over} #<\n", 'criteria.avoidance.0.obstacle'),
 'avoidance_bad_side': (base() + "criteria:\n  avoidance:\n    - {obstacle: wall, side: around} #<\n", 'criteria.avoidance.0.side'),
 'mover_bad_stop': (base(world_extra="  moving_obstacles:\n    - {name: robot, shape: cylinder, radius_m: 0.2, height_m: 1, waypoints_W: [[0, 1, 0.5], [0, -1, 0.5]], stop: never} #<\n"), 'world.moving_obstacles.0.stop'),
 'fusion_weight_range': (base() + "localization:\n  mode: drift\n  fusion_weight: 1.5 #<\n", 'localization.fusion_weight'),
 'arena_inverted': ("name: bad\nworld:\n  arena: {type: box, min_W: [3, -3, 0], max_W: [-3, 3, 6]} #<\nstart: {pos_W: [0, 0, 1]}\nmission: {goal_W: [0, 0, 2]}\n", 'world.arena.max_W'),
 'not_a_mapping': ("- name: bad #<\n- seed: 1\n", '(document)'),
 'wind_gust_validator': (base() + "wind:\n  gusts:\n    - {start_s: 1, rise_s: 0.5, hold_s: -1, amplitude_W_mps: [1, 0, 0]} #<\n", 'wind.gusts.0'),
 'wind_region_inverted': (base() + "wind:\n  region: {enabled: true, min_W: [0, 0, 0], max_W: [1, -1, 2]} #<\n", 'wind.region.max_W'),
 'snapshot_unknown_camera': (base() + "snapshots:\n  enabled: true\n  cameras: [chase, drone_eye] #<\n", 'snapshots.cameras.1'),
 'snapshot_unknown_event': (base() + "snapshots:\n  events: [start, landing] #<\n", 'snapshots.events.1'),
 'snapshot_negative_time': (base() + "snapshots:\n  times_s: [1, -2] #<\n", 'snapshots.times_s.1'),
 'video_odd_width': (base() + "video:\n  width: 641 #<\n", 'video.width'),
 'camera_looks_at_itself': (base(world_extra="  cameras:\n    - {name: corner, pos_W: [1, 1, 1], lookat_W: [1, 1, 1]} #<\n"), 'world.cameras.0.lookat_W'),
 'wind_random_validator': (base() + "wind:\n  random: {enabled: true, speed_min_mps: 3, speed_max_mps: 1} #<\n", 'wind.random'),
}
for f in os.listdir(D):
    if f.endswith('.yaml'): os.remove(os.path.join(D, f))
for name, (text, key) in sorted(cases.items()):
    lines = text.splitlines()
    idx = [i for i, l in enumerate(lines) if '#<' in l]
    assert len(idx) == 1, name
    line = idx[0] + 2  # 1-based, after the header line
    with open(os.path.join(D, name + '.yaml'), 'w') as fh:
        fh.write(f"# expect: {line} {key}\n" + text)
print(len(cases))
