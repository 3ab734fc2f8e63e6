#!/usr/bin/env python3
"""The fidelity report: the paper's figures beside this simulator's, per experiment.

    python3 tools/fidelity_report.py SWEEP_DIR... --out docs/fidelity.md [--command TEXT]

Reads the runs of `dwa3d-sim sweep` folders (scenarios/sweeps/fidelity_walls.yaml and
fidelity_scenes.yaml; tools/fidelity.sh flies both and calls this) and writes one Markdown file:
per experiment, each figure the paper gives (quoted, with its section) beside ours in the default
mode and in the paper's exact one (dwa.as_published): median and range over the seeds, their
ratio, and a verdict (within 20 %, or why not). Qualitative claims (the side flown, when a
manoeuvre happens) are measured from each run's trajectory.csv.

Times are from the start of navigation (the first trajectory row past waiting_for_map), as the
paper's velocity plots start at take-off. Exit 2 (nothing written) when a folder holds no sweep.
"""
import argparse
import csv
import json
import math
import os
import statistics
import sys
import tempfile

# Why a figure is off, where the cause is known (measured; docs/decisions.md has the story).
# Keyed by (experiment id, figure id, mode); mode is "default" or "as_published". Shown only
# where the verdict is off, partly or fails.
WINDOW = ("stuck before the wall (no progress for 30 s). The cause is the dynamic window over T = "
          "0.1 s (ours; docs/decisions.md \"Dynamic window horizon\"): with the paper's Delta t, "
          "`dwa3d-sim run scenarios/wall_lateral.yaml --set dwa.r_search_m=1.0 --set "
          "dwa.window_horizon_s=1.0`, it passes beside the wall and arrives in 17.4 s, as it does "
          "as published.")
FINAL_APPROACH = ("it hovers about 0.5 m above the goal: as printed, the 1.5 m beam reaches the "
                  "arena's wall 1 m behind the goal and the vertical preset climbs away from it. "
                  "Our final approach (`planner.goal_horizon`, docs/decisions.md \"Final "
                  "approach\") ends the beam at the goal; the default with `--set "
                  "planner.goal_horizon=false` is stuck the same way.")
ORBIT = ("it orbits the goal on its 0.38 m turning circle (0.3 m/s, 0.79 rad/s) without coming "
         "within 0.3 m of it: nothing in G slows it near the goal. Our final approach "
         "(`planner.goal_horizon`, docs/decisions.md \"Final approach\") does; the default with "
         "`--set planner.goal_horizon=false` also orbits (`rings_pass_through`: 36.7 s after "
         "orbiting; `moving_obstacle_stop`: stuck).")
CLOCK = ("our scene puts the hidden column 2.35 m after the start, and the dodge comes a few "
         "seconds into navigation; in the paper's 6 x 6 m arena, at the speeds it plots "
         "(up to 0.4 m/s after the dodge), 21 s of flight before it would be over 8 m, so the "
         "paper's clock presumably starts before navigation (take-off). Not comparable as a time.")
NARROW_AS_PUBLISHED = ("as printed, V_d spans V_s over Delta t and there is no swept body: the "
                       "drone flies faster and turns its side into the columns (docs/decisions.md "
                       "\"Over 50 seeds\": 41 of 50 collide).")
REASONS = {
    ("wall_lateral@1.0", "outcome", "default"): WINDOW,
    ("wall_lateral@1.0", "side.wall", "default"): WINDOW,
    ("narrow_gaps", "right_turn_t", "default"): CLOCK,
    ("narrow_gaps", "right_turn_t", "as_published"): CLOCK,
    ("narrow_gaps", "outcome", "as_published"): NARROW_AS_PUBLISHED,
    ("narrow_gaps", "outcome", "default"): (
        "seed 5 slides toward b_right at 0.6 m/s (2.8 cm of true clearance at t = 14 s) and from "
        "t = 16 s climbs and sinks beside it: a forward command's beam meets b_right just past "
        "R_drone (Dist 0.01), a climb's or a descent's, vertical, passes b_right's voxels above and "
        "below the body 0.381 m across (Dist 0.89), and G prefers them (docs/decisions.md \"the "
        "body's volume free\": 44 of 50 noisy seeds arrive, none collides)."),
    ("narrow_gaps", "max_vx_after", "default"): (
        "after the gaps ours accelerates to v_max_x (0.75 m/s) in the open; why the paper's stayed "
        "at 0.4 m/s is not known (its plot is the velocity the vehicle flew)."),
}
REASONS[("gallery", "room_in_t", "default")] = REASONS[("gallery", "room_in_t", "as_published")] = (
    "the paper's 50 s is when the inspection starts, not the entry: it turns at about 35 s and "
    "\"accelerates to cross the door\"; ours enters 3 s after its turn, and leaves within 20 %.")
REASONS[("faster_six_cylinders", "speed", "default")] = (
    "ours flies at v_max_x (0.3 m/s) nearly throughout (its distance over its time); why the "
    "paper's averaged 0.21-0.25 m/s with the same v_max_x is not known.")
REASONS[("faster_hall", "time", "default")] = REASONS[("faster_hall", "distance", "default")] = (
    "docs/decisions.md \"The FASTER scenes\" measures where the first version's 84 s went and "
    "fixes what was ours; what is left over the paper's is distance, not waiting (ours flies at "
    "the paper's speed): the first RRT* path is 13.0-13.2 m, and 16-22 fresh replans a flight, "
    "often on the other side, add the rest.")
for _wall in ("wall_vertical", "wall_vertical_rrt_star", "wall_vertical_rrt_star_size_aware"):
    REASONS[(_wall + "@1.5", "outcome", "as_published")] = FINAL_APPROACH
for _scene in ("rings_pass_through", "moving_obstacle_stop", "moving_obstacle_continue"):
    REASONS[(_scene, "outcome", "as_published")] = ORBIT


def read_json(path):
    with open(path) as f:
        return json.load(f)


class Run:
    def __init__(self, folder, result):
        self.folder = folder
        self.result = result
        params = dict(result["run"]["params"])
        self.as_published = params.get("dwa.as_published", "false") == "true"
        self.r_search = params.get("dwa.r_search_m")
        self.scenario = os.path.splitext(os.path.basename(result["run"]["scenario"]))[0]
        self.seed = result["run"]["seed"]
        self.status = result["status"]
        path = os.path.join(folder, "summary.json")
        self.summary = read_json(path) if os.path.exists(path) else {}
        self._trajectory = None

    @property
    def outcome(self):
        return self.summary.get("outcome", self.status)

    def avoidance(self, obstacle):
        for a in self.summary.get("avoidance", []):
            if a["obstacle"] == obstacle:
                return a["observed"]
        return None

    def trajectory(self):
        """Rows of trajectory.csv as dicts of floats (state kept as text), from navigation on,
        with t re-based to its start."""
        if self._trajectory is None:
            rows = []
            path = os.path.join(self.folder, "trajectory.csv")
            if os.path.exists(path):
                with open(path) as f:
                    for r in csv.DictReader(f):
                        if r["state"] == "waiting_for_map" and not rows:
                            continue
                        rows.append({k: (v if k == "state" else float(v)) for k, v in r.items()})
            t0 = rows[0]["t"] if rows else 0.0
            for r in rows:
                r["t"] -= t0
            self._trajectory = rows
        return self._trajectory


def load(folders):
    """The finished runs of every folder, and the program versions of their manifests."""
    runs, versions = [], set()
    for folder in folders:
        root = os.path.join(folder, "runs")
        if not os.path.exists(os.path.join(folder, "manifest.json")) or not os.path.isdir(root):
            raise SystemExit(f"fidelity_report.py: {folder}: no sweep here (no manifest.json)")
        versions.add(read_json(os.path.join(folder, "manifest.json"))["program_version"])
        for name in sorted(os.listdir(root)):
            path = os.path.join(root, name, "result.json")
            if os.path.exists(path):
                runs.append(Run(os.path.join(root, name), read_json(path)))
    return runs, sorted(versions)


def select(runs, scenario, as_published, r_search=None):
    return [
        r
        for r in runs
        if r.scenario == scenario
        and r.as_published == as_published
        and (r_search is None or r.r_search == r_search)
    ]


# --- measures on one run (None: not measurable in this run) ------------------------------------


def summary_value(key):
    def f(run):
        v = run.summary.get(key)
        return v if run.outcome == "success" and isinstance(v, (int, float)) else None

    return f


def dwa_median_ms(run):
    v = run.result.get("metrics", {}).get("dwa3d_median_s")
    return None if v is None else 1000.0 * v


def onset_x(run):
    """x of the first point 0.1 m off the start's line (y) or height (z): where the avoidance
    starts, the wall standing at x = 0."""
    rows = run.trajectory()
    if not rows:
        return None
    y0, z0 = rows[0]["y"], rows[0]["z"]
    for r in rows:
        if abs(r["y"] - y0) > 0.1 or abs(r["z"] - z0) > 0.1:
            return r["x"]
    return None


HIDDEN_X_M = -0.05  # narrow_gaps.yaml: the hidden column's x


def near_hidden(rows):
    return [r for r in rows if abs(r["x"] - HIDDEN_X_M) <= 1.0]


def hardest_right_turn_t(run):
    """Time of the strongest right rotation (most negative measured yaw rate) while within 1 m
    (in x) of the hidden column: the dodge the paper describes."""
    rows = near_hidden(run.trajectory())
    return min(rows, key=lambda r: r["wz"])["t"] if rows else None


def slowdown_at_right_turn(run):
    """Whether the forward speed drops around the strongest right rotation: the least v_x within
    1 s after it below the v_x 1 s before it."""
    rows = run.trajectory()
    if not rows:
        return None
    t = hardest_right_turn_t(run)
    before = [r["vx"] for r in rows if t - 1.0 <= r["t"] < t]
    after = [r["vx"] for r in rows if t <= r["t"] <= t + 1.0]
    return bool(before and after and min(after) < before[0])


def max_vx_after_right_turn(run):
    rows = run.trajectory()
    if not rows or run.outcome != "success":
        return None
    t = hardest_right_turn_t(run)
    return max(r["vx"] for r in rows if r["t"] > t + 2.0)


def first_t(pred):
    def f(run):
        for r in run.trajectory():
            if pred(r):
                return r["t"]
        return None

    return f


def last_t(pred):
    def f(run):
        t = None
        for r in run.trajectory():
            if pred(r):
                t = r["t"]
        return t

    return f


def warehouse_back_to_height_t(run):
    """First time past the stack (x > 4.5 m) the drone is within 0.1 m of its start height."""
    rows = run.trajectory()
    if not rows:
        return None
    z0 = rows[0]["z"]
    climbed = False
    for r in rows:
        climbed = climbed or r["z"] > z0 + 0.3
        if climbed and r["x"] > 4.5 and abs(r["z"] - z0) < 0.1:
            return r["t"]
    return None


def tunnel_height_gap(run):
    """Median true height of the return minus the outbound one over the gallery (x in [2, 8] m),
    the first goal splitting them (its x is the furthest reached)."""
    rows = run.trajectory()
    if not rows or run.outcome != "success":
        return None
    k = max(range(len(rows)), key=lambda i: rows[i]["x"])
    out = [r["z"] for r in rows[:k] if 2.0 <= r["x"] <= 8.0]
    back = [r["z"] for r in rows[k:] if 2.0 <= r["x"] <= 8.0]
    return statistics.median(back) - statistics.median(out) if out and back else None


def robot_y_at(run, t_nav):
    """The continue case's robot: y along x = 0.6 m, 0.3 m/s from y = -1.6 m once it starts, to
    y = 2.4 m. t_nav is navigation time; the robot's start is in summary.json (simulated time)."""
    robots = run.summary.get("moving_obstacles") or []
    if not robots or robots[0].get("start_t_s") is None:
        return None
    t0_sim = run.summary["sim_time_s"] - run.trajectory()[-1]["t"]
    t = t0_sim + t_nav - robots[0]["start_t_s"]
    return min(2.4, -1.6 + 0.3 * max(0.0, t))


def crossing(run):
    """The row where the drone crosses the robot's track (x = 0.6 m)."""
    for r in run.trajectory():
        if r["x"] >= 0.6:
            return r
    return None


def passes_behind(run):
    r = crossing(run)
    if r is None:
        return None
    y = robot_y_at(run, r["t"])
    return None if y is None else r["y"] < y  # the robot moves to +y: behind is below it


def side_of_stopped_robot(run):
    r = crossing(run)
    robots = run.summary.get("moving_obstacles") or []
    if r is None or not robots:
        return None
    return "left" if r["y"] > robots[0]["final_W"][1] else "right"


# --- the experiments ---------------------------------------------------------------------------
# A figure: (id, what, paper's words, paper's number or None, measure, kind). kind "number"
# compares the median with the number (within 20 %); "claim" counts the runs where the measure
# holds (it returns a bool); "info" only shows it.

LAB = "Laboratory Experiments"
FIELD = "Field Experiments"
FASTER = "Comparison with FASTER"


def outcome_figure(expected="success"):
    return ("outcome", "outcome", "the flight reaches its goal", None,
            lambda r: r.outcome == expected, "claim")


def side_figure(obstacle, side, words, section):
    return (f"side.{obstacle}", f"passes {obstacle} {side}", words, None,
            lambda r, o=obstacle, s=side: None if r.avoidance(o) is None else r.avoidance(o) == s,
            "claim", section)


WALL_SECTION = LAB + ", Wall Scenario"
EXPERIMENTS = []


def wall_experiment(scenario, planner, side):
    preset = "vertical (K_psi 0.8, K_z 0.2)" if side == "over" else "lateral (K_psi 0.2, K_z 0.8)"
    for r_search in ("1.0", "1.5"):
        EXPERIMENTS.append({
            "id": f"{scenario}@{r_search}",
            "title": f"Wall, {planner}, {preset}, r_search {r_search} m",
            "scenario": scenario, "r_search": r_search, "section": WALL_SECTION,
            "figures": [
                outcome_figure(),
                side_figure("wall", side,
                            "\"for Kz > K_psi, lateral avoidance is preferred ...; otherwise, "
                            "vertical is\"", WALL_SECTION),
                ("onset_x", "x where the avoidance starts (wall at x = 0)",
                 "\"the lower r_search is, the later is produced the reaction to the obstacle\"; "
                 "\"after adding the global planner, the obstacle evasion starts earlier\" "
                 "(compared across rows below)", None, onset_x, "info"),
            ],
        })


for scenario, planner in (("wall_vertical", "naive"), ("wall_vertical_rrt_star", "RRT*"),
                          ("wall_vertical_rrt_star_size_aware", "size-aware RRT*")):
    wall_experiment(scenario, planner, "over")
for scenario, planner in (("wall_lateral", "naive"), ("wall_lateral_rrt_star", "RRT*"),
                          ("wall_lateral_rrt_star_size_aware", "size-aware RRT*")):
    wall_experiment(scenario, planner, "beside")

NG = LAB + ", Narrow Gaps Scenario"
EXPERIMENTS += [
    {"id": "narrow_gaps", "title": "Narrow gaps (v_max_x 0.75 m/s)", "scenario": "narrow_gaps",
     "section": NG, "figures": [
         outcome_figure(),
         ("right_turn_t", "time of the strongest right rotation near the hidden column (s)",
          "\"a strong right rotation coupled with a deceleration around t ~ 21s\"", 21.0,
          hardest_right_turn_t, "number"),
         ("right_turn_slows", "slows down at that rotation",
          "\"coupled with a deceleration\"", None, slowdown_at_right_turn, "claim"),
         ("max_vx_after", "highest v_x after it (m/s)",
          "\"the drone does not need to slow down, it even accelerates up to 0.4 m/s\"", 0.4,
          max_vx_after_right_turn, "number"),
     ]},
    {"id": "rings_pass_through", "title": "Rings, straight pass-through",
     "scenario": "rings_pass_through", "section": LAB + ", Rings", "figures": [
         outcome_figure(),
         side_figure("ring_1", "through", "\"a straight pass-through\" (both rings)", LAB),
         side_figure("ring_2", "through", "\"a straight pass-through\" (both rings)", LAB),
     ]},
    {"id": "rings_side_exit", "title": "Rings, side exit through the lateral ring",
     "scenario": "rings_side_exit", "section": LAB + ", Rings", "figures": [
         outcome_figure(),
         side_figure("ring_front", "through", "\"a side exit through a lateral ring\" (entering "
                     "by the front one)", LAB),
         side_figure("ring_left", "through", "\"leaving through the ring at the left\"", LAB),
     ]},
    {"id": "moving_obstacle_stop", "title": "Moving obstacle that stops on the path (0.3 m/s)",
     "scenario": "moving_obstacle_stop", "section": LAB + ", Moving obstacle", "figures": [
         outcome_figure(),
         ("no_contact", "no contact", "\"then avoiding laterally the obstacle\"", None,
          lambda r: r.summary.get("contacts") == 0 if r.summary else None, "claim"),
         ("side", "side of the stopped robot", "\"avoiding laterally\"", None,
          side_of_stopped_robot, "info"),
     ]},
    {"id": "moving_obstacle_continue", "title": "Moving obstacle that keeps moving (0.3 m/s)",
     "scenario": "moving_obstacle_continue", "section": LAB + ", Moving obstacle", "figures": [
         outcome_figure(),
         ("behind", "passes behind the robot",
          "\"finally it finds room to pass behind the UGV\"", None, passes_behind, "claim"),
     ]},
    {"id": "warehouse", "title": "Warehouse (v_max_x 0.3 m/s)", "scenario": "warehouse",
     "section": FIELD + ", Warehouse Scenario", "figures": [
         outcome_figure(),
         side_figure("stack", "over", "\"The first set of obstacles (wall) are sorted flying "
                     "over them\"", FIELD),
         side_figure("crate", "beside", "\"while the rest are avoided laterally\"", FIELD),
         ("over_t", "time over the stack's centre (s)",
          "\"the avoidance flying over the first set of obstacles around t ~ 17s\"", 17.0,
          first_t(lambda r: r["x"] >= 4.0), "number"),
         ("back_t", "time back at the start height past it (s)",
          "\"followed by a return to the desired height, t ~ 24s\"", 24.0,
          warehouse_back_to_height_t, "number"),
     ]},
    {"id": "gallery", "title": "Gallery inspection (v_max_x 0.3 m/s)", "scenario": "gallery",
     "section": FIELD + ", Facilities Gallery Scenario", "figures": [
         outcome_figure(),
         ("turn_t", "time the heading passes 45 deg left (s)",
          "\"Around t = 35s, it orients towards the entrance performing a 90 deg left "
          "rotation\"", 35.0, first_t(lambda r: r["yaw"] > math.pi / 4), "number"),
         ("room_in_t", "time it enters the room (s)",
          "\"the room inspection ... occurs between t = 50s and t = 80s\"", 50.0,
          first_t(lambda r: r["y"] > 1.6), "number"),
         ("room_out_t", "time it leaves the room (s)", "(as above)", 80.0,
          last_t(lambda r: r["y"] > 1.6), "number"),
     ]},
    {"id": "tunnel", "title": "Somport tunnel inspection (v_max_x 0.3 m/s)", "scenario": "tunnel",
     "section": FIELD + ", Somport Tunnel Inspection", "figures": [
         outcome_figure(),
         ("height_gap", "return minus outbound median height over the slope (m)",
          "\"Notice the different attitude in the outbound and return paths\"", None,
          tunnel_height_gap, "info"),
     ]},
]
for scenario, title, t, d, v in (
        ("faster_six_cylinders", "FASTER scene 1: six cylinders", (21.6, 27.2), (5.4, 5.8),
         (0.25, 0.21)),
        ("faster_hall", "FASTER scene 2: the 11 m hall", (49.0, 50.0), (12.5, 12.7),
         (0.26, 0.25))):
    table = "Table " + ("\"DWA-3D and FASTER results from sorting the set of six obstacles\""
                        if "six" in scenario else "\"results from the 11 meters flights\"")
    EXPERIMENTS.append({
        "id": scenario, "title": title, "scenario": scenario, "section": FASTER, "figures": [
            outcome_figure(),
            ("time", "time to goal (s)", f"{table}: DWA-3D 1 {t[0]} s, DWA-3D 2 {t[1]} s "
             "(mean compared)", sum(t) / 2, summary_value("time_to_goal_s"), "number"),
            ("distance", "path length (m)", f"DWA-3D 1 {d[0]} m, DWA-3D 2 {d[1]} m",
             sum(d) / 2, summary_value("path_length_m"), "number"),
            ("speed", "mean speed (m/s)", f"DWA-3D 1 {v[0]} m/s, DWA-3D 2 {v[1]} m/s",
             sum(v) / 2, summary_value("mean_speed_xy_mps"), "number"),
        ]})


# --- the report --------------------------------------------------------------------------------


def fmt(x):
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, str):
        return x
    return f"{x:.3g}" if abs(x) < 100 else f"{x:.0f}"


def cell(kind, values, paper):
    """(ours, ratio, verdict) for the values of one mode's runs."""
    present = [v for v in values if v is not None]
    if not values:
        return "not flown", "", ""
    if kind == "claim":
        holds = sum(1 for v in present if v)
        verdict = "holds" if holds == len(values) else ("fails" if holds == 0 else "partly")
        return f"{holds} of {len(values)} runs", "", verdict
    if not present:
        return f"none of {len(values)} runs", "", "not measurable"
    if all(isinstance(v, str) for v in present):
        counts = {}
        for v in present:
            counts[v] = counts.get(v, 0) + 1
        return ", ".join(f"{k} {n}" for k, n in sorted(counts.items())), "", ""
    med = statistics.median(present)
    ours = f"{fmt(med)} [{fmt(min(present))}, {fmt(max(present))}]"
    if len(present) < len(values):
        ours += f" ({len(present)} of {len(values)} runs)"
    if kind != "number" or paper is None:
        return ours, "", ""
    ratio = med / paper
    return ours, f"{ratio:.2f}", "within 20 %" if 0.8 <= ratio <= 1.2 else "off"


def anchor(title):
    """GitHub's anchor of a Markdown heading."""
    keep = "".join(c for c in title.lower() if c.isalnum() or c in " -_")
    return keep.replace(" ", "-")


def report(runs, versions, command):
    lines = [
        "# Fidelity: the paper's experiments here",
        "",
        "Generated by `tools/fidelity.sh` (do not edit by hand): " + command + ".",
        "",
        "Each experiment flies 5 seeds in two modes: **default** (this testbed's DWA-3D) and **as "
        "published** (`dwa.as_published: true`, the paper's algorithm as printed; "
        "docs/decisions.md \"DWA-3D as printed\"). Ours: the median over the seeds [least, "
        "greatest]; a number counts the successful runs only where it needs the goal reached. "
        "Ratio: our median over the paper's figure; within 20 % or off. Claims: in how many "
        "runs the paper's statement holds. Times are from the start of navigation. Where a "
        "figure is off, the reason follows the table when it is known; otherwise it is not yet "
        "explained. The wall scenes "
        "have no sensor noise: with the naive planner their 5 seeds fly one flight.",
        "",
    ]
    if versions:
        lines += ["Program version: " + ", ".join(versions) + ".", ""]
    modes = (("default", False), ("as_published", True))
    # Every cell once, (experiment, figure, mode) -> (kind, (ours, ratio, verdict)); and the runs
    # of each experiment and mode.
    cells, chosen = {}, {}
    for e in EXPERIMENTS:
        for mode, published in modes:
            sel = select(runs, e["scenario"], published, e.get("r_search"))
            chosen[(e["id"], mode)] = sel
            for fig in e["figures"]:
                fid, _, _, paper, measure, kind = fig[:6]
                cells[(e["id"], fid, mode)] = (kind, cell(kind, [measure(r) for r in sel], paper))
    tally = {"within 20 %": 0, "off": 0, "holds": 0, "partly": 0, "fails": 0}
    for _, (_, _, verdict) in cells.values():
        if verdict in tally:
            tally[verdict] += 1
    lines += ["## Summary", "",
              "| experiment | default: arrived | figures within 20 % | claims hold | as published: "
              "arrived | figures within 20 % | claims hold |", "|---|---|---|---|---|---|---|"]
    for e in EXPERIMENTS:
        row = [f"[{e['title']}](#{anchor(e['title'])})"]
        for mode, _ in modes:
            sel = chosen[(e["id"], mode)]
            if not sel:
                row += ["not flown", "-", "-"]
                continue
            verdicts = {"number": [], "claim": []}
            for fig in e["figures"]:
                kind, (_, _, verdict) = cells[(e["id"], fig[0], mode)]
                if kind in verdicts and fig[0] != "outcome":
                    verdicts[kind].append(verdict)
            numbers, claims = verdicts["number"], verdicts["claim"]
            arrived = sum(1 for r in sel if r.outcome == "success")
            row += [f"{arrived} of {len(sel)}",
                    f"{numbers.count('within 20 %')} of {len(numbers)}" if numbers else "-",
                    f"{claims.count('holds')} of {len(claims)}" if claims else "-"]
        lines.append("| " + " | ".join(row) + " |")
    lines.append("")
    for e in EXPERIMENTS:
        lines += [f"## {e['title']}", "", f"Paper: \"{e['section']}\". Scenario "
                  f"`scenarios/{e['scenario']}.yaml`" +
                  (f", `dwa.r_search_m={e['r_search']}`" if e.get("r_search") else "") + ".", "",
                  "| figure | paper | default | ratio | verdict | as published | ratio | verdict |",
                  "|---|---|---|---|---|---|---|---|"]
        notes = []
        for fig in e["figures"]:
            fid, what, words = fig[:3]
            row = [what, words.replace("|", "\\|")]
            for mode, _ in modes:
                _, (ours, ratio, verdict) = cells[(e["id"], fid, mode)]
                reason = REASONS.get((e["id"], fid, mode))
                if verdict in ("off", "partly", "fails") and reason:
                    notes.append(f"- {what}, {mode.replace('_', ' ')}: {reason}")
                row += [ours, ratio, verdict]
            lines.append("| " + " | ".join(row) + " |")
        lines += [""] + notes + ([""] if notes else [])
        failed = [r for mode, _ in modes for r in chosen[(e["id"], mode)] if r.outcome != "success"]
        if failed:
            lines += ["Runs that did not succeed: " + ", ".join(
                f"`{os.path.basename(r.folder)}` ({r.outcome})" for r in failed) + ".", ""]
    lines += ["## Across the wall rows", ""] + wall_orderings(runs) + [""]
    dwa = {m: [dwa_median_ms(r) for r in runs if r.as_published == m] for m in (False, True)}
    lines += [
        "## DWA-3D's computation time", "",
        "Paper (\"Discussion\"): \"It does not only remain bounded under 100 ms, but also it has "
        "small variability, being stable about 40 ms\" (a Jetson Orin Nano). Ours, each run's "
        "median cycle, on this machine (wall clock, a host measure): default " +
        cell("info", [v for v in dwa[False] if v is not None], None)[0] + " ms; as published " +
        cell("info", [v for v in dwa[True] if v is not None], None)[0] + " ms.", "",
        "## Tally", "",
        ", ".join(f"{k}: {n}" for k, n in tally.items()) + " (figures x modes).", ""]
    return "\n".join(lines)


def order(a, b):
    """Whether a lies past b by more than 1 cm (a tenth of a voxel): yes, the same, or no."""
    return "yes" if a > b + 0.01 else ("the same" if abs(a - b) <= 0.01 else "no")


def wall_orderings(runs):
    """The paper's two orderings of where the avoidance starts, checked per mode on medians."""
    out = []

    def med(scenario, r_search, published):
        v = [onset_x(r) for r in select(runs, scenario, published, r_search)]
        v = [x for x in v if x is not None]
        return statistics.median(v) if v else None

    for published, mode in ((False, "default"), (True, "as published")):
        later, earlier = [], []
        for side in ("vertical", "lateral"):
            naive = f"wall_{side}"
            a, b = med(naive, "1.0", published), med(naive, "1.5", published)
            if a is not None and b is not None:
                later.append(f"{naive} {fmt(a)} vs {fmt(b)}: {order(a, b)}")
            for planner in ("rrt_star", "rrt_star_size_aware"):
                for rs in ("1.0", "1.5"):
                    p, n = med(f"{naive}_{planner}", rs, published), med(naive, rs, published)
                    if p is not None and n is not None:
                        earlier.append(f"{naive}_{planner} r {rs}: {fmt(p)} vs {fmt(n)}: "
                                       f"{order(n, p)}")
        out += [f"- {mode}: with r_search 1 m the naive flight reacts later (larger x) than with "
                "1.5 m: " + ("; ".join(later) or "not flown") + ".",
                f"- {mode}: with a global planner the avoidance starts earlier (smaller x) than "
                "naive at the same r_search: " + ("; ".join(earlier) or "not flown") + "."]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("sweeps", nargs="+", help="dwa3d-sim sweep output folders")
    ap.add_argument("--out", required=True, help="the Markdown file to write")
    ap.add_argument("--command", default="`tools/fidelity.sh`",
                    help="how the runs were made, quoted in the report")
    a = ap.parse_args()
    try:
        runs, versions = load(a.sweeps)
    except SystemExit as e:
        print(e, file=sys.stderr)
        return 2
    text = report(runs, versions, a.command)
    out_dir = os.path.dirname(os.path.abspath(a.out))
    fd, tmp = tempfile.mkstemp(dir=out_dir, prefix=".fidelity.")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
