#!/usr/bin/env python3
"""Writes the generated dwa3d-sim cases of the corpus (README.md) into cases/dwa3d-sim/.

Each case below is (name, files, cmd, expect). In a scenario text, the line marked "#<" is the
line the message must name ({line} in expect). Rerun after editing; it rewrites only its own
cases (the folders it names) and leaves every other case alone.
"""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "cases", "dwa3d-sim")

ARENA = "  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 6]}\n"
WALL = ("    - {name: wall, type: wall, pos_W: [0, 0, 0], length_m: 1.5, thickness_m: 0.3,"
        " height_m: 1}\n")


def scen(world_extra="", top="", start="start: {pos_W: [-2, 0, 1]}\n",
         mission="mission: {goal_W: [2, 0, 1]}\n", tail="", arena=ARENA):
    return ("name: bad\n" + top + "world:\n" + arena + "  obstacles:\n" + WALL + world_extra +
            start + mission + tail)


GOOD = scen()
CASES = []


def case(name, files, cmd, expect):
    CASES.append((name, files, cmd, expect))


def run_case(name, text, key, extra_args="", files=None):
    """A scenario refused by `run` at the marked line and `key`."""
    lines = text.split("\n")
    marked = [i for i, l in enumerate(lines) if "#<" in l]
    line = marked[0] + 1 if marked else 1
    text = text.replace(" #<", "").replace("#<", "")
    f = {"scenario.yaml": text}
    f.update(files or {})
    case("scenario_" + name, f, "run {case}/scenario.yaml --out {out}" + extra_args,
         "{case}/scenario.yaml:%d: %s" % (line, key))


def obstacle(o):
    return scen(world_extra="    - " + o + " #<\n")


# ---- nonsense accepted before: cross-checks and magnitudes ------------------------------------
run_case("start_inside_obstacle",
         scen(world_extra="    - {name: b, type: box, pos_W: [-2, 0, 1], size_m: [1, 1, 1]}\n",
              start="start: {pos_W: [-2, 0, 1]} #<\n"), "start.pos_W: inside obstacle 'b'")
run_case("goal_inside_obstacle",
         scen(world_extra="    - {name: c, type: cylinder, pos_W: [2, 0, 1], radius_m: 0.5,"
              " height_m: 2}\n", mission="mission: {goal_W: [2, 0, 1]} #<\n"),
         "mission.goal_W: inside obstacle 'c'")
run_case("goal_inside_wall",
         scen(mission="mission: {goal_W: [0, 0, 0.5]} #<\n"), "mission.goal_W: inside obstacle 'wall'")
run_case("second_goal_inside_sphere",
         scen(world_extra="    - {name: s, type: sphere, pos_W: [1, 1, 1], radius_m: 0.4}\n",
              mission="mission:\n  goals_W:\n    - [2, 0, 1]\n    - [1, 1, 1.1] #<\n"),
         "mission.goals_W.1: inside obstacle 's'")
run_case("start_inside_pipe",
         scen(world_extra="    - {name: p, type: pipe, from_W: [-2, -1, 1], to_W: [-2, 1, 1],"
              " radius_m: 0.2}\n", start="start: {pos_W: [-2, 0, 1]} #<\n"),
         "start.pos_W: inside obstacle 'p'")
run_case("start_inside_slope",
         scen(world_extra="    - {name: sl, type: slope, pos_W: [-2, 0, 1], size_m: [2, 1, 0.2],"
              " pitch_rad: 0.3}\n", start="start: {pos_W: [-2, 0, 1]} #<\n"),
         "start.pos_W: inside obstacle 'sl'")
run_case("obstacle_x_1e308", obstacle("{name: far, type: box, pos_W: [1e308, 0, 1], size_m: [1, 1, 1]}"),
         "world.obstacles.1.pos_W.0: out of range")
run_case("obstacle_x_beyond_10km", obstacle("{name: far, type: box, pos_W: [20000, 0, 1], size_m: [1, 1, 1]}"),
         "world.obstacles.1.pos_W: must be in [-10000, 10000], got 20000 (component 0)")
run_case("obstacle_size_huge", obstacle("{name: big, type: box, pos_W: [1, 1, 1], size_m: [1e7, 1, 1]}"),
         "world.obstacles.1.size_m.0: out of range")
run_case("obstacle_yaw_huge", obstacle("{name: b, type: box, pos_W: [1, 1, 1], size_m: [1, 1, 1], yaw_rad: 1000}"),
         "world.obstacles.1.yaw_rad: must be in [-100, 100]")
run_case("obstacle_name_nul", obstacle('{name: "a\\0b", type: box, pos_W: [1, 1, 1], size_m: [1, 1, 1]}'),
         "world.obstacles.1.name: must not contain control characters")
run_case("obstacle_name_newline", obstacle('{name: "a\\nb", type: box, pos_W: [1, 1, 1], size_m: [1, 1, 1]}'),
         "world.obstacles.1.name: must not contain control characters")
run_case("obstacle_name_too_long", obstacle("{name: " + "n" * 300 + ", type: box, pos_W: [1, 1, 1], size_m: [1, 1, 1]}"),
         "world.obstacles.1.name: longer than 256 bytes")
run_case("time_limit_1e300", scen(top="time_limit_s: 1e300 #<\n"), "time_limit_s: out of range")
run_case("time_limit_1e9", scen(top="time_limit_s: 1e9 #<\n"), "time_limit_s: out of range")
run_case("time_limit_over_an_hour", scen(top="time_limit_s: 4000 #<\n"),
         "time_limit_s: must be in (0, 3600], got 4000")
run_case("criteria_time_limit_over_an_hour", scen(tail="criteria:\n  time_limit_s: 5000 #<\n"),
         "criteria.time_limit_s: must be in (0, 3600], got 5000")
run_case("wind_1e6", scen(tail="wind:\n  constant_W_mps: [1e6, 0, 0] #<\n"),
         "wind.constant_W_mps: must be at most 50 m/s")
run_case("wind_gust_100", scen(tail="wind:\n  gusts:\n    - {start_s: 1, rise_s: 1, hold_s: 1, amplitude_W_mps: [0, 100, 0]} #<\n"),
         "wind.gusts.0.amplitude_W_mps: must be at most 50 m/s")
run_case("wind_random_100", scen(tail="wind:\n  random: {enabled: true, speed_min_mps: 1, speed_max_mps: 100} #<\n"),
         "wind.random.speed_max_mps: must be in [0, 50], got 100")
run_case("drift_1e6", scen(tail="localization:\n  mode: drift\n  drift_xy_m_per_sqrt_s: 1e6 #<\n"),
         "localization.drift_xy_m_per_sqrt_s: must be in [0, 1], got 1000000")
run_case("drift_yaw_5", scen(tail="localization:\n  mode: drift\n  drift_yaw_rad_per_sqrt_s: 5 #<\n"),
         "localization.drift_yaw_rad_per_sqrt_s: must be in [0, 1], got 5")
run_case("start_yaw_1e300", scen(start="start: {pos_W: [-2, 0, 1], yaw_rad: 1e300} #<\n"),
         "start.yaw_rad: out of range")
run_case("start_yaw_500", scen(start="start:\n  pos_W: [-2, 0, 1]\n  yaw_rad: 500 #<\n"),
         "start.yaw_rad: must be in [-100, 100]")
run_case("arena_1e308", scen(arena="  arena: {type: box, min_W: [-1e308, -3, 0], max_W: [1e308, 3, 6]} #<\n"),
         "world.arena.min_W.0: out of range")
run_case("arena_10km_at_10cm",
         scen(arena="  arena: {type: box, min_W: [-5000, -5000, 0], max_W: [5000, 5000, 6]} #<\n"),
         "world.arena.max_W: the arena holds more than 2.5e7 voxels")
run_case("arena_beyond_coordinate_limit",
         scen(arena="  arena: {type: box, min_W: [-3, -3, 0], max_W: [20000, 3, 6]} #<\n"),
         "world.arena.max_W: must be in [-10000, 10000], got 20000 (component 0)")
run_case("arena_beyond_map_reach",
         scen(arena="  arena: {type: box, min_W: [-400, -1, 0], max_W: [-398, 1, 2]} #<\n",
              start="start: {pos_W: [-399.5, 0, 1]}\n", mission="mission: {goal_W: [-398.5, 0, 1]}\n",
              tail="planner:\n  map: {resolution_m: 0.01}\n").replace(WALL, "    - {name: wall, type: box, pos_W: [-399, 0.8, 1.8], size_m: [0.1, 0.1, 0.1]}\n"),
         "world.arena.max_W: lies beyond the map's reach")
run_case("mover_waypoint_far",
         scen(world_extra="  moving_obstacles:\n    - name: m\n      shape: sphere\n      radius_m: 0.2\n"
              "      waypoints_W:\n        - [0, 1, 1]\n        - [50000, 1, 1] #<\n"),
         "world.moving_obstacles.0.waypoints_W.1: must be in [-10000, 10000], got 50000 (component 0)")
run_case("camera_far",
         scen(world_extra="  cameras:\n    - {name: eye, pos_W: [0, 90000, 1], lookat_W: [0, 0, 1]} #<\n"),
         "world.cameras.0.pos_W: must be in [-10000, 10000], got 90000 (component 1)")
# ---- the ranges of each struct's Serialize (scenario.h, render_config.h) ------------------------
run_case("camera_fovy_180",
         scen(world_extra="  cameras:\n    - {name: eye, pos_W: [0, -4, 3], lookat_W: [0, 0, 1], fovy_deg: 180} #<\n"),
         "world.cameras.0.fovy_deg: must be in (0, 180), got 180")
run_case("ring_segments_3",
         obstacle("{name: r, type: ring, pos_W: [0, 2, 2], radius_m: 0.5, tube_radius_m: 0.05, segments: 3}"),
         "world.obstacles.1.segments: must be in [6, 360], got 3")
run_case("slope_pitch_2",
         obstacle("{name: s, type: slope, pos_W: [0, 2, 1], size_m: [2, 1, 0.2], pitch_rad: 2}"),
         "world.obstacles.1.pitch_rad: must be in (-1.5708, 1.5708), got 2")
run_case("room_wall_thickness_0",
         obstacle("{name: r, type: room, pos_W: [0, 2, 0], size_m: [1, 1, 2], thickness_m: 0}"),
         "world.obstacles.1.thickness_m: must be > 0, got 0")
run_case("mover_speed_0",
         scen(world_extra="  moving_obstacles:\n    - name: m\n      shape: sphere\n      radius_m: 0.2\n"
              "      waypoints_W: [[0, 1, 1], [1, 1, 1]]\n      speed_mps: 0 #<\n"),
         "world.moving_obstacles.0.speed_mps: must be > 0, got 0")
run_case("mover_shape_wall",
         scen(world_extra="  moving_obstacles:\n    - name: m\n      shape: wall #<\n"
              "      waypoints_W: [[0, 1, 1], [1, 1, 1]]\n"),
         "world.moving_obstacles.0.shape: must be box, cylinder or sphere")
run_case("snapshot_width_8", scen(tail="snapshots:\n  width: 8 #<\n"),
         "snapshots.width: must be in [16, 8192], got 8")
run_case("video_fps_0", scen(tail="video:\n  fps: 0 #<\n"), "video.fps: must be in (0, 240], got 0")
run_case("controller_rate_0", scen(tail="vehicle: {controller_rate_hz: 0} #<\n"),
         "vehicle.controller_rate_hz: must be in (0, 1000], got 0")
# ---- the planner's parameter limits (Dwa3dParams) ---------------------------------------------
for name, kv, key in [
        ("dwa_beam_step_1e-6", "delta_psi_rad: 1e-6", "dwa.delta_psi_rad: gives a beam of up to"),
        ("dwa_theta_step_1e-4", "delta_theta_rad: 1e-4", "dwa.delta_theta_rad: gives a beam of up to"),
        ("dwa_velocity_step_1e-9", "v_step_x_mps: 1e-9", "dwa.v_step_x_mps: must be at least 1e-6"),
        ("dwa_vz_step_1e-5", "v_step_z_mps: 1e-5", "dwa.v_step_z_mps: gives a dynamic window of up to"),
        ("dwa_yaw_rate_step_1e-5", "w_step_z_radps: 1e-5", "dwa.w_step_z_radps: gives a dynamic window of up to"),
        ("dwa_r_search_1e6", "r_search_m: 1e6", "dwa.r_search_m: must be at most 100 m"),
        ("dwa_prediction_1000s", "prediction_dt_s: 1000", "dwa.prediction_dt_s: must be at most 100 s"),
        ("dwa_swept_spacing_1e-4", "swept_spacing_m: 1e-4", "dwa.swept_spacing_m: gives"),
        ("dwa_v_max_500", "v_max_x_mps: 500", "dwa.v_max_x_mps: must be at most 100 m/s"),
        ("dwa_acceleration_1e5", "a_max_x_mps2: 1e5", "dwa.a_max_x_mps2: must be at most 1000"),
        ("dwa_r_drone_50", "r_search_m: 60\n  r_drone_m: 50", "dwa.r_drone_m: must be at most 10 m"),
        ("dwa_old_name_v_max_x", "v_max_x: 0.5", "dwa.v_max_x: renamed to v_max_x_mps")]:
    run_case(name, scen(tail="dwa:\n  " + kv + " #<\n"), key)
# ---- sensors -----------------------------------------------------------------------------------
run_case("lidar_columns_1e6", scen(tail="sensors:\n  lidar:\n    columns: 1000000 #<\n"),
         "sensors.lidar.columns: must be in [512, 2048], got 1000000")
run_case("lidar_columns_text", scen(tail="sensors:\n  lidar:\n    columns: many #<\n"), "sensors.lidar.columns: expected an integer")
BEAMS_OK = '{"beam_altitude_angles": [%s], "beam_azimuth_angles": [%s]}' % (
    ", ".join(str(45 - 90 * i / 31) for i in range(32)), ", ".join("0" for _ in range(32)))
for name, text in [("not_json", "this is not JSON\n"), ("empty", ""),
                   ("wrong_count", '{"beam_altitude_angles": [1, 2], "beam_azimuth_angles": [0, 0]}\n'),
                   ("array_top", "[1, 2, 3]\n")]:
    run_case("beam_metadata_" + name,
             scen(tail="sensors:\n  lidar:\n    beam_metadata: beams.json #<\n"),
             "sensors.lidar.beam_metadata", files={"beams.json": text})
run_case("beam_metadata_dev_zero", scen(tail="sensors:\n  lidar:\n    beam_metadata: /dev/zero #<\n"),
         "sensors.lidar.beam_metadata: file not found")
# ---- meshes and MJCF ---------------------------------------------------------------------------
def stl(tris, count=None):
    head = b"binary stl".ljust(80, b" ") + struct.pack("<I", len(tris) if count is None else count)
    body = b"".join(struct.pack("<12fH", 0, 0, 1, *t, 0) for t in tris)
    return head + body


TRI = (0, 0, 0, 1, 0, 0, 0, 1, 0)
MESH = "    - {name: m, type: mesh, pos_W: [1, 1, 1], file: %s} #<\n"
for name, fname, data, why in [
        ("stl_empty", "m.stl", b"", "not a binary STL (shorter than its 84-byte header)"),
        ("stl_no_triangles", "m.stl", stl([]), "an STL without triangles"),
        ("stl_truncated", "m.stl", stl([TRI] * 4, count=10), "not a binary STL: its header counts 10"),
        ("stl_ascii", "m.stl", b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
         b"vertex 0 1 0\nendloop\nendfacet\nendsolid x\n", "not a binary STL"),
        ("stl_count_1e8", "m.stl", stl([TRI], count=100000000), "not a binary STL: its header counts 100000000"),
        ("obj_empty", "m.obj", b"", "an OBJ without faces"),
        ("obj_vertices_only", "m.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\n", "an OBJ without faces"),
        ("obj_garbage", "m.obj", b"\x00\x01\x02 binary junk\n", "an OBJ without faces"),
        ("ply_extension", "m.ply", b"ply\nformat ascii 1.0\nend_header\n", "must be an .stl, .obj or .msh file"),
        ("obj_bad_index", "m.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "m.obj:4: face vertex '9' names a vertex"),
        ("stl_degenerate", "m.stl", stl([(0,) * 9] * 4), "MuJoCo cannot load the world")]:
    run_case("mesh_" + name, scen(world_extra=MESH % fname), "world.obstacles.1.file: " + why,
             files={fname: data})
for name, data in [("text", b"hello, not XML\n"), ("html", b"<html><body/></html>\n"),
                   ("empty", b""), ("bad_attribute", b"<mujoco><worldbody><geom type=\"sphere\" size=\"x\"/></worldbody></mujoco>\n")]:
    run_case("mjcf_include_" + name,
             scen(world_extra="  mjcf_include: extra.xml #<\n"), "world.mjcf_include",
             files={"extra.xml": data})
run_case("mjcf_include_dev_zero", scen(world_extra="  mjcf_include: /dev/zero #<\n"),
         "world.mjcf_include: file not found")
for name, count, size, why in [
        ("stl_1e8_triangles", 100000000, 84 + 50 * 100000000, "larger than 64 MiB (the mesh limit)"),
        ("stl_300k_triangles", 300000, 84 + 50 * 300000, "more than 200000 triangles (the mesh limit)")]:
    gen = ("import struct, sys\nd = sys.argv[1]\nwith open(d + '/m.stl', 'wb') as f:\n"
           "    f.write(b' ' * 80 + struct.pack('<I', %d))\n    f.truncate(%d)\n"
           "with open(d + '/scenario.yaml', 'w') as f:\n    f.write(%r)\n"
           % (count, size, scen(world_extra=MESH.replace(" #<", "") % "m.stl")))
    case("scenario_mesh_" + name, {"generate.py": gen}, "run {gen}/scenario.yaml --out {out}",
         "{gen}/scenario.yaml:6: world.obstacles.1.file: " + why)
# ---- sizes and streams -------------------------------------------------------------------------
def generated(name, program_text, expect):
    """A scenario too big to commit: generate.py writes it as {gen}/scenario.yaml."""
    gen = "import sys\nwith open(sys.argv[1] + '/scenario.yaml', 'w') as f:\n" + program_text
    case("scenario_" + name, {"generate.py": gen}, "run {gen}/scenario.yaml --out {out}",
         "{gen}/scenario.yaml:" + expect)


generated("obstacles_1e5",
          "    f.write('name: many\\nworld:\\n  obstacles:\\n    - &o {name: b, type: box, pos_W: [1, 1, 1],"
          " size_m: [0.1, 0.1, 0.1]}\\n')\n    f.write('    - *o\\n' * 99999)\n"
          "    f.write('mission: {goal_W: [2, 0, 1]}\\n')\n",
          "3: world.obstacles: 100000 elements, more than the limit of 10000")
generated("geoms_over_limit",
          "    f.write('name: many\\nworld:\\n  arena: {type: box, min_W: [-21, -21, 0], max_W: [21, 21, 4]}\\n"
          "  obstacles:\\n')\n    for i in range(4000):\n"
          "        f.write('  - {name: r%d, type: ring, pos_W: [%.1f, %.1f, 3.8], radius_m: 0.1, tube_radius_m: 0.02,"
          " axis_W: [0, 0, 1], segments: 6}\\n' % (i, -19.8 + 0.4 * (i // 100), -19.8 + 0.4 * (i % 100)))\n"
          "    f.write('start: {pos_W: [0, 0, 1]}\\nmission: {goal_W: [2, 0, 1]}\\n')\n",
          "4: world.obstacles: the world has 24005 geoms, more than the limit of 20000")
generated("deep_nesting", "    f.write('name: deep\\nworld: ' + '[' * 100000 + '\\n')\n", "3: (yaml)")
run_case("alias_bomb_unknown_key",
         "name: bomb\na: &a [x, x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
         "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
         "e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]\nf: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]\n"
         "g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]\nh: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g, *g]\n"
         "i: [*h, *h, *h, *h, *h, *h, *h, *h, *h, *h]\n" + GOOD.replace("name: bad\n", ""),
         "a: unknown key")
CASES[-1] = (CASES[-1][0], CASES[-1][1], CASES[-1][2], "{case}/scenario.yaml:2: a: unknown key")
run_case("alias_bomb_in_times",
         "name: bomb\nsnapshots:\n  times_s: &d [&c [&b [&a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]]]] #<\n" +
         GOOD.replace("name: bad\n", ""), "snapshots.times_s.0: expected a scalar")
run_case("empty_file", "", "(document): must be a mapping")
run_case("binary_garbage", "\x01\x02\x03\x04 \xff\xfe", "")
CASES[-1] = (CASES[-1][0], {"scenario.yaml": b"\x00\x01\x02\x03\xff\xfe\x00garbage"}, CASES[-1][2],
             "{case}/scenario.yaml:1: (document): must be a mapping")
run_case("waypoints_list_too_long",
         scen(world_extra="  moving_obstacles:\n    - name: m\n      shape: sphere\n      radius_m: 0.2\n"
              "      waypoints_W: #<\n" + "        - [0, 1, 1]\n" * 10001),
         "world.moving_obstacles.0.waypoints_W: 10001 elements")
run_case("snapshot_times_too_many",
         scen(tail="snapshots:\n  times_s: [" + ", ".join(["1"] * 10001) + "] #<\n"),
         "snapshots.times_s: 10001 elements")
run_case("controller_rate_not_dividing_physics", scen(tail="vehicle: {controller_rate_hz: 333}\n"),
         "")
CASES[-1] = (CASES[-1][0], CASES[-1][1], CASES[-1][2],
             "{case}/scenario.yaml:8: vehicle.controller_rate_hz: controller period must be a whole number")
case("scenario_dev_zero", {}, "run /dev/zero --out {out}", "/dev/zero:1: (file): larger than 1 MiB")
case("scenario_is_a_folder", {}, "run {case} --out {out}", "{case}:1: (file): is a folder")
case("scenario_missing", {}, "run {case}/none.yaml --out {out}", "{case}/none.yaml:1: (file): cannot open")
case("scenario_50_mb", {"generate.py": "import sys\nwith open(sys.argv[1] + '/big.yaml', 'w') as f:\n"
                        "    f.write('name: big\\nflows:\\n')\n    line = '  - [1, 2, 3, 4, 5, 6, 7, 8]\\n'\n"
                        "    f.write(line * (50 * 1024 * 1024 // len(line)))\n"},
     "run {gen}/big.yaml --out {out}", "{gen}/big.yaml:1: (file): larger than 1 MiB")
case("scenario_1_gb_sparse", {"generate.py": "import sys\nwith open(sys.argv[1] + '/huge.yaml', 'wb') as f:\n"
                              "    f.truncate(1 << 30)\n"},
     "run {gen}/huge.yaml --out {out}", "{gen}/huge.yaml:1: (file): larger than 1 MiB")
# ---- --set, --seed and the other options of run ------------------------------------------------
W = "run {src}/scenarios/wall_lateral.yaml --out {out} "
for name, arg, expect in [
        ("set_time_limit_1e300", "--set time_limit_s=1e300", "--set:1: time_limit_s: out of range"),
        ("set_beam_step_1e-6", "--set dwa.delta_psi_rad=1e-6", "--set:1: dwa.delta_psi_rad: gives a beam"),
        ("set_velocity_step_1e-9", "--set dwa.v_step_x_mps=1e-9", "--set:1: dwa.v_step_x_mps"),
        ("set_no_equals", "--set time_limit_s", "--set:1: time_limit_s: expected key.path=value"),
        ("set_empty_key", "--set =3", "--set:1: =3: expected key.path=value"),
        ("set_empty_component", "--set dwa..k_z=1", "--set:1: dwa..k_z: empty key component"),
        ("set_unknown_key", "--set colour=red", "--set:1: colour: unknown key"),
        ("set_no_such_element", "--set world.obstacles.99.name=x", "--set:1: world.obstacles.99: no such element"),
        ("set_vector_short", "--set start.pos_W=[1,2]", "--set:1: start.pos_W: expected [x, y, z]"),
        ("set_vector_nan", "--set start.pos_W=[.nan,0,1]", "--set:1: start.pos_W.0: must be finite"),
        ("set_malformed_value", "--set 'start.pos_W=[1,2'", "--set:1: start.pos_W: bad value"),
        ("set_seed_negative", "--set seed=-1", "--set:1: seed: expected a non-negative integer"),
        ("set_seed_past_2_64", "--set seed=18446744073709551616", "--set:1: seed: expected a non-negative integer"),
        ("set_alias_bomb",
         "--set 'description=[&a [1,1,1,1,1,1,1,1,1,1], &b [*a,*a,*a,*a,*a,*a,*a,*a,*a,*a], "
         "&c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b], &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c], "
         "&e [*d,*d,*d,*d,*d,*d,*d,*d,*d,*d], [*e,*e,*e,*e,*e,*e,*e,*e,*e,*e]]'",
         "--set:1: description: too large a value"),
        ("set_wind_1e6", "--set wind.constant_W_mps=[1e6,0,0]", "--set:1: wind.constant_W_mps: must be at most 50 m/s"),
        ("set_start_in_wall", "--set start.pos_W=[0,0,0.5]", "--set:1: start.pos_W: inside obstacle"),
        ("seed_negative", "--seed -1", "--seed"),
        ("seed_past_2_64", "--seed 18446744073709551616", "--seed"),
        ("seed_text", "--seed abc", "--seed"),
        ("seed_fraction", "--seed 1.5", "--seed"),
        ("video_fps_nan", "--video-fps nan", "--video-fps"),
        ("video_fps_huge", "--video --video-fps 1e9", "--set:1: video.fps: out of range"),
        ("record_unknown", "--record everything", "--record"),
        ("unknown_option", "--colour red", "--colour"),
        ("vehicle_missing", "--vehicle {case}/none.xml", "vehicle_model: file not found"),
        ("vehicle_dev_zero", "--vehicle /dev/zero", "vehicle_model: file not found"),
        ("out_is_a_file", "", "cannot create the folder")]:
    if name == "out_is_a_file":
        case("run_" + name, {"file.txt": "a file\n"},
             "run {src}/scenarios/wall_lateral.yaml --out {case}/file.txt/sub", expect)
    else:
        case("run_" + name, {}, W + arg, expect)
for name, data in [("text", "hello\n"), ("not_mjcf", "<robot name='urdf'/>\n"), ("empty", "")]:
    case("run_vehicle_" + name, {"vehicle.xml": data}, W + "--vehicle {case}/vehicle.xml",
         "--vehicle: {case}/vehicle.xml: MuJoCo cannot load it")
case("run_missing_out", {}, "run {src}/scenarios/wall_lateral.yaml", "--out")
case("run_no_scenario", {}, "run --out {out}", "scenario")
case("unknown_subcommand", {}, "fly-to-the-moon", "subcommand")
case("no_subcommand", {}, "--", "subcommand")

# ---- fly -----------------------------------------------------------------------------------------
CSV = "t,vx,vz,wz\n0,0.5,0,0\n2,0,0,0\n"
for name, text, expect in [
        ("vx_1e300", "t,vx,vz,wz\n0,1e300,0,0\n2,0,0,0\n", "commands.csv:2: vx and vz must be within +-50 m/s"),
        ("wz_huge", "t,vx,vz,wz\n0,0,0,1e6\n2,0,0,0\n", "commands.csv:2: wz must be within +-20 rad/s"),
        ("vz_nan", "t,vx,vz,wz\n0,0,nan,0\n2,0,0,0\n", "commands.csv:2: vz is not"),
        ("header_wrong", "time,vx,vz,wz\n0,0,0,0\n2,0,0,0\n", "commands.csv:1: expected the header"),
        ("three_fields", "t,vx,vz,wz\n0,0,0\n2,0,0,0\n", "commands.csv:2: expected 4 values"),
        ("t_decreasing", "t,vx,vz,wz\n0,0,0,0\n2,0,0,0\n1,0,0,0\n", "commands.csv:4: t must strictly increase"),
        ("t_beyond_an_hour", "t,vx,vz,wz\n0,0,0,0\n4000,0,0,0\n", "commands.csv:3: t beyond the 3600 s limit"),
        ("first_row_late", "t,vx,vz,wz\n1,0,0,0\n2,0,0,0\n", "commands.csv:2: the first row must start at t=0"),
        ("one_row", "t,vx,vz,wz\n0,0,0,0\n", "commands.csv"),
        ("empty", "", "commands.csv:1: empty file"),
        ("text_value", "t,vx,vz,wz\n0,fast,0,0\n2,0,0,0\n", "commands.csv:2: vx is not a number")]:
    case("fly_csv_" + name, {"commands.csv": text}, "fly --commands {case}/commands.csv --out {out}",
         "{case}/" + expect)
FLY = "fly --commands {case}/commands.csv --out {out} --model {src}/models/hexarotor_f550.xml "
for name, arg, expect in [
        ("wind_1e6", "--wind 1e6,0,0", "at most 50 m/s"),
        ("wind_nan", "--wind nan,0,0", "wind"),
        ("wind_two_values", "--wind 1,2", "--wind"),
        ("gust_five_values", "--gust 1,1,1,1,1", "--gust"),
        ("gust_text", "--gust 1,1,1,a,0,0", "--gust"),
        ("gust_huge", "--gust 1,1,1,1000,0,0", "at most 50 m/s"),
        ("random_gusts_inverted", "--random-gusts 3,1", "wind options"),
        ("seed_negative", "--seed -1", "--seed"),
        ("seed_past_2_64", "--seed 18446744073709551616", "--seed"),
        ("model_missing", "--model {case}/none.xml", "none.xml"),
        ("model_not_mjcf", "--model {case}/commands.csv", "commands.csv: XML parse error"),
        ("out_folder_missing", "", "the directory does not exist")]:
    cmd = FLY + arg
    if name.startswith("model_"):
        cmd = "fly --commands {case}/commands.csv --out {out} " + arg
    if name == "out_folder_missing":
        cmd = "fly --commands {case}/commands.csv --out {out}/sub/state.csv --model {src}/models/hexarotor_f550.xml"
    case("fly_" + name, {"commands.csv": CSV}, cmd, expect)
case("fly_csv_dev_zero", {}, "fly --commands /dev/zero --out {out}", "/dev/zero:0: larger than 1 MiB")
case("fly_csv_missing", {}, "fly --commands {case}/none.csv --out {out}", "{case}/none.csv:0: cannot open")
case("fly_csv_folder", {}, "fly --commands {case} --out {out}", "{case}:0: is a folder")

# ---- lidar ---------------------------------------------------------------------------------------
L = "lidar --model {src}/tests/bad_inputs/data/lidar_room.xml --out {out} "
LP = L + "--pose 0 0 1 0 0 0 "
for name, arg, expect in [
        ("pose_1e308", "--pose 1e308 0 1 0 0 0", "--pose: x, y and z must be within +-1e4 m"),
        ("pose_far", "--pose 0 50000 1 0 0 0", "--pose: x, y and z must be within +-1e4 m"),
        ("pose_angle_huge", "--pose 0 0 1 0 0 1e300", "--pose: roll, pitch and yaw must be within"),
        ("pose_nan", "--pose nan 0 1 0 0 0", "--pose"),
        ("pose_five_values", "--pose 0 0 1 0 0", "--pose"),
        ("pose_text", "--pose 0 0 one 0 0 0", "--pose")]:
    case("lidar_" + name, {}, L + arg, expect)
for name, arg, expect in [
        ("columns_777", "--columns 777", "columns"),
        ("columns_1e6", "--columns 1000000", "columns"),
        ("seed_negative", "--seed -1", "--seed"),
        ("stamp_nan", "--stamp nan", "--stamp"),
        ("stamp_huge", "--stamp 1e300", "--stamp"),
        ("beams_missing", "--beams {case}/none.json", "none.json"),
        ("beams_dev_zero", "--beams /dev/zero", "larger than 1 MiB"),
        ("config_missing", "--config {case}/none.json", "none.json"),
        ("model_missing", "", "none.xml"),
        ("out_folder_missing", "", "output folder does not exist"),
        ("range_image_folder_missing", "--range-image {out}/sub/image.csv", "output folder does not exist")]:
    cmd = LP + arg
    if name == "model_missing":
        cmd = "lidar --model {case}/none.xml --pose 0 0 1 0 0 0 --out {out}"
    if name == "out_folder_missing":
        cmd = "lidar --model {src}/tests/bad_inputs/data/lidar_room.xml --pose 0 0 1 0 0 0 --out {out}/sub/c.csv"
    case("lidar_" + name, {}, cmd, expect)
for name, text, expect in [("not_json", "not json", "not valid JSON"),
                           ("unknown_key", '{"colour": "red"}', "colour"),
                           ("columns_1e6", '{"columns": 1000000}', "columns"),
                           ("nan_range", '{"max_range_m": NaN}', "not valid JSON")]:
    case("lidar_config_" + name, {"config.json": text}, LP + "--config {case}/config.json", expect)
for name, text, expect in [("not_json", "{", "not valid JSON"),
                           ("wrong_count", '{"beam_altitude_angles": [1], "beam_azimuth_angles": [0]}', "beams.json"),
                           ("strings", '{"beam_altitude_angles": ["a"], "beam_azimuth_angles": ["b"]}', "beams.json")]:
    case("lidar_beams_" + name, {"beams.json": text}, LP + "--beams {case}/beams.json", expect)
case("lidar_model_not_mjcf", {"model.xml": "<html/>"},
     "lidar --model {case}/model.xml --pose 0 0 1 0 0 0 --out {out}", "model.xml")

# ---- render --------------------------------------------------------------------------------------
R = "render {src}/scenarios/wall_lateral.yaml --out {out} "
for name, arg, expect in [
        ("time_nan", "--time nan", "--time"),
        ("time_huge", "--time 1e300", "--time"),
        ("width_huge", "--width 100000", "snapshots.width"),
        ("camera_unknown", "--camera nowhere", "nowhere"),
        ("scenario_dev_zero", "", "/dev/zero:1: (file): larger than 1 MiB"),
        ("set_bad", "--set dwa.k_z=2", "--set:1: dwa"),
        ("out_folder_missing", "", "no such folder")]:
    cmd = R + arg
    if name == "scenario_dev_zero":
        cmd = "render /dev/zero --out {out}"
    if name == "out_folder_missing":
        cmd = "render {src}/scenarios/wall_lateral.yaml --out {out}/sub/frame.png"
    case("render_" + name, {}, cmd, expect)
case("render_mesh_empty", {"scenario.yaml": scen(world_extra=MESH.replace(" #<", "") % "m.stl"), "m.stl": b""},
     "render {case}/scenario.yaml --out {out}", "{case}/scenario.yaml:6: world.obstacles.1.file")

# ---- sweep ---------------------------------------------------------------------------------------
def sweep_case(name, text, expect, extra=""):
    lines = text.split("\n")
    marked = [i for i, l in enumerate(lines) if "#<" in l]
    line = marked[0] + 1 if marked else 1
    case("sweep_" + name, {"sweep.yaml": text.replace(" #<", "")},
         "sweep {case}/sweep.yaml --out {out} " + extra, "{case}/sweep.yaml:%d: %s" % (line, expect))


SW = "name: s\nscenarios: [{src}/tests/data/batch/tiny.yaml]\n"
TINY = "scenarios: [../../../../data/batch/tiny.yaml]\n"
sweep_case("seeds_1e6", "name: s\n" + TINY + "seeds: {first: 1, count: 1000000} #<\n",
           "seeds.count: must be in [1, 10000]", "--plan-only")
sweep_case("grid_product_too_big", "name: s\n" + TINY + "grid: #<\n  - time_limit_s: [" +
           ", ".join(str(3 + i) for i in range(30)) + "]\n  - dwa.k_psi: [" +
           ", ".join("0.%02d" % (10 + i) for i in range(30)) + "]\n  - stuck_after_s: [" +
           ", ".join(str(5 + i) for i in range(30)) + "]\n", "grid: more than 10000 runs", "--plan-only")
CASES[-1] = (CASES[-1][0], CASES[-1][1], CASES[-1][2], CASES[-1][3].replace(".yaml:3:", ".yaml:4:"))
sweep_case("value_alias_bomb", "name: s\n" + TINY + "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1] #<\n", "a: unknown key")
sweep_case("set_value_alias_bomb", "name: s\n" + TINY +
           "set:\n  description: [&a [1,1,1,1,1,1,1,1,1,1], &b [*a,*a,*a,*a,*a,*a,*a,*a,*a,*a], "
           "&c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b], &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c], "
           "[*d,*d,*d,*d,*d,*d,*d,*d,*d,*d]] #<\n", "set.description: too large a value")
sweep_case("timeout_nan", "name: s\n" + TINY + "timeout_s: .nan #<\n", "timeout_s: expected a positive number")
sweep_case("name_with_slash", "name: a/b #<\n" + TINY, "name: must be a non-empty word")
sweep_case("seed_key_in_set", "name: s\n" + TINY + "set:\n  seed: 3 #<\n", "set.seed: runs take their seeds from seeds:")
sweep_case("seeds_negative", "name: s\n" + TINY + "seeds: [1, -2] #<\n", "seeds.1: expected a non-negative integer")
sweep_case("seeds_repeated", "name: s\n" + TINY + "seeds: [1, 1] #<\n", "seeds.1: repeated seed")
sweep_case("scenario_dev_zero", "name: s\nscenarios: [/dev/zero] #<\n", "scenarios.0: /dev/zero: no such file")
case("sweep_axis_1e6_plan_only",
     {"generate.py": "import sys\nwith open(sys.argv[1] + '/sweep.yaml', 'w') as f:\n"
      "    f.write('name: s\\nscenarios: [%s]\\ngrid:\\n  - time_limit_s: [' % sys.argv[0].rsplit('/', 4)[0].replace('tests/bad_inputs/cases', '') )\n"},
     "", "")
CASES.pop()
for n, expect in [(1000000, "1: (file): larger than 1 MiB (the input limit)"),
                  (200000, "4: grid.0.time_limit_s: 200000 values, more than a sweep's 10000 runs")]:
    case("sweep_axis_%d_plan_only" % n,
         {"generate.py": "import os, sys\nsrc = os.path.dirname(os.path.abspath(__file__))\n"
          "tiny = os.path.normpath(os.path.join(src, '../../../../data/batch/tiny.yaml'))\n"
          "with open(os.path.join(sys.argv[1], 'sweep.yaml'), 'w') as f:\n"
          "    f.write('name: s\\nscenarios: [%s]\\ngrid:\\n  - time_limit_s: [' % tiny)\n"
          "    f.write(','.join(str(1 + i % 9) for i in range(" + str(n) + ")))\n    f.write(']\\n')\n"},
         "sweep {gen}/sweep.yaml --out {out} --plan-only", "{gen}/sweep.yaml:" + expect)
for name, arg, expect in [("progress_nan", "--progress-every-s nan", "--progress-every-s"),
                          ("progress_negative", "--progress-every-s -5", "--progress-every-s"),
                          ("jobs_zero", "-j 0", "-j"),
                          ("shard_inverted", "--shard 3/2", "--shard")]:
    case("sweep_" + name, {}, "sweep {src}/tests/data/batch/tiny.yaml --out {out} " + arg, expect)
case("sweep_file_dev_zero", {}, "sweep /dev/zero --out {out}", "/dev/zero:1: (file): larger than 1 MiB")
case("sweep_file_missing", {}, "sweep {case}/none.yaml --out {out}", "{case}/none.yaml:1: (file): cannot open")

# ---- suite, merge, report -----------------------------------------------------------------------
case("suite_folder_missing", {}, "suite {case}/none --out {out}", "none")
# A bad scenario or --set in a suite is a failed row (exit 1), not a refusal: the suite's design.
case("suite_timeout_nan", {}, "suite {src}/tests/data/figures --out {out} --timeout-s nan", "--timeout-s")
case("suite_timeout_negative", {}, "suite {src}/tests/data/figures --out {out} --timeout-s -1", "--timeout-s")
case("merge_folder_missing", {}, "merge {case}/a {case}/b --out {out}", "{case}/a")
case("report_folder_missing", {}, "report {case}/none", "none")


def main():
    for name, files, cmd, expect in CASES:
        d = os.path.join(ROOT, name)
        os.makedirs(d, exist_ok=True)
        for f in os.listdir(d):
            os.remove(os.path.join(d, f))
        for fname, data in files.items():
            mode = "wb" if isinstance(data, bytes) else "w"
            with open(os.path.join(d, fname), mode) as fh:
                fh.write(data)
        with open(os.path.join(d, "cmd"), "w") as fh:
            fh.write(cmd + "\n")
        with open(os.path.join(d, "expect"), "w") as fh:
            fh.write(expect + "\n")
    print(f"{len(CASES)} cases written to {ROOT}")


if __name__ == "__main__":
    main()
