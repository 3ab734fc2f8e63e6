#!/usr/bin/python3
"""Figures and a comparison table for `dwa3d-sim run` folders, in the style of the DWA-3D paper.

    python3 tools/figures.py PATH... --out FIGDIR

Each PATH is a run folder (written by `dwa3d-sim run SCENARIO.yaml --out DIR`) or a suite folder
(`dwa3d-sim suite`: one run folder per subfolder; subfolders without summary.json are skipped).
A run folder's files:
  summary.json            outcome, time_to_goal_s, path_length_m, mean_speed_xy_mps, ... (required)
  trajectory.csv          one row per navigator cycle: true pose, commanded and executed
                          velocities, navigator state (required)
  timing.csv              wall-clock time of each stage per cycle (0 where it did not run)
  paths.json              the global paths, [{t, waypoints: [[x, y, z], ...]}, ...]
  world.json              the world's geoms posed in W (WorldJson, sim/include/report/dwa3d/sim/report/
                          replay.h): the arena, obstacles, moving obstacles at their start
  scenario.effective.yaml start pose, mission goals, v_max_x_mps, navigator period, goal radius
A missing optional file (the last four) leaves its layer out, with a warning on stderr.

Writes into FIGDIR (created if needed), for each run NAME (its folder's name, prefixed with its
parent folder's name where two runs would share one):
  NAME.trajectory.png     top (x-y) and side (x-z; y-z where the flight runs along y) views: the
                          true trajectory coloured by executed v_x, the global paths dashed, start
                          and goals, obstacles from world.json (arena walls as outlines; moving
                          obstacles dashed, at their start and at their final position)
  NAME.velocity.png       commanded vs executed v_x, v_z, w_z, and executed v_y over time
  NAME.cycle_times.png    box plots of the cycle time per stage (ms), navigator period marked
and for all the runs together:
  cycle_times.png         DWA-3D and total cycle time per run (box plots, ms)
  trajectories.png        the trajectories of runs that share a world (the same obstacle
                          geometry, whatever the scenario's name), overlaid, one colour per run;
                          written only for groups of two or more runs. Where several groups
                          exist, each is trajectories.FIRST.png, after its first run's NAME.
  comparison.md, .csv, .png  per run: scenario, seed, outcome, verdict, time to goal (s),
                          distance (m), mean xy speed (m/s), min clearance (m), as in the paper's
                          FASTER tables (the CSV keeps summary.json's numbers exactly)
Every file is written atomically (a temporary file in FIGDIR, then os.replace). Exit 0 on success,
listing the files written on stdout; exit 2 for bad input (`figures.py: FILE: reason` on stderr),
with nothing written. Needs Debian's python3-matplotlib, python3-numpy, python3-scipy (the convex
hulls and quaternions) and python3-yaml.
"""
import argparse
import csv
import io
import json
import math
import os
import re
import sys
import tempfile
from dataclasses import dataclass, field

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    import yaml
    from matplotlib.collections import LineCollection
    from matplotlib.colors import ListedColormap, Normalize
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Patch, Polygon
    from scipy.spatial import ConvexHull, QhullError
    from scipy.spatial.transform import Rotation
except ImportError as e:
    print(f"figures.py: {sys.executable}: needs python3-matplotlib, python3-numpy, "
          f"python3-scipy and python3-yaml (Debian; tools/setup.sh): {e}", file=sys.stderr)
    sys.exit(2)

DPI = 100
OBSTACLE = "#bf4033"
MOVER = "#e6991a"
ARENA = "0.55"
GOAL = "tab:green"
COMMANDED = "tab:red"
EXECUTED = "tab:blue"
# Darker is faster, as in the paper's wall figures; the slowest end stays visible.
SPEED_CMAP = ListedColormap(plt.get_cmap("Purples")(np.linspace(0.3, 1.0, 256)))
TRAJ_NUMBERS = ("t", "x", "y", "z", "cmd_vx", "cmd_vz", "cmd_wz", "vx", "vy", "vz", "wz")
TIMING_NUMBERS = ("t", "map_insert_s", "global_plan_s", "dwa_s")
STAGES = (("map insertion", "map_insert_s"), ("global plan", "global_plan_s"),
          ("DWA-3D", "dwa_s"))
# summary.json numbers the figures and the table use: key -> may be null.
SUMMARY_NUMBERS = {"time_to_goal_s": True, "path_length_m": False, "mean_speed_xy_mps": False,
                   "min_clearance_m": True}
TABLE = (("run", "Run", None), ("scenario", "Scenario", None), ("seed", "Seed", None),
         ("outcome", "Outcome", None), ("verdict", "Verdict", None),
         ("time_to_goal_s", "T (s)", 1), ("path_length_m", "Dist. (m)", 2),
         ("mean_speed_xy_mps", "Mean vel. xy (m/s)", 2),
         ("min_clearance_m", "Min clearance (m)", 3))
TOP, SIDE_X, SIDE_Y = (0, 1), (0, 2), (1, 2)
MIN_RATIO, MAX_RATIO = 0.5, 3.0  # width / height of a view
FIGURE_MAX_W = 15.0  # inches


class InputError(Exception):
    def __init__(self, path, reason):
        super().__init__(f"{path}: {reason}")


def warn(message):
    print("figures.py: warning: " + message, file=sys.stderr)


@dataclass
class Geom:
    name: str
    kind: str  # "obstacle", "arena" or "mover"
    points: np.ndarray  # world-frame points whose convex hull is the geom
    body: str = ""
    origin: np.ndarray = None  # the body's position (movers)


@dataclass
class Run:
    folder: str
    name: str
    summary: dict
    traj: dict
    states: list
    timing: dict = None
    paths: list = field(default_factory=list)
    geoms: list = field(default_factory=list)
    start: np.ndarray = None
    goals: list = field(default_factory=list)
    goal_radius_m: float = None
    ground_z_m: float = 0.0
    v_max_x_mps: float = None
    period_s: float = 0.1
    mover_finals: dict = field(default_factory=dict)  # moving obstacle body -> final position


# ---------------------------------------------------------------------------------------------
# Reading


def read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise InputError(path, e.strerror or str(e)) from None
    except ValueError as e:
        raise InputError(path, f"not JSON: {e}") from None


def read_csv(path, numbers, optional=()):
    """Columns of a CSV file: {name: float array} for numbers (each finite), {name: [str]} for
    the optional text columns ([] where the file has no such column)."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            lines = list(enumerate(csv.reader(f), start=1))
    except OSError as e:
        raise InputError(path, e.strerror or str(e)) from None
    except (csv.Error, UnicodeDecodeError) as e:
        raise InputError(path, f"not CSV: {e}") from None
    lines = [(n, row) for n, row in lines if row]
    if not lines:
        raise InputError(path, "empty")
    header = lines[0][1]
    missing = [c for c in numbers if c not in header]
    if missing:
        raise InputError(path, "no column " + ", ".join(missing))
    rows = lines[1:]
    if not rows:
        raise InputError(path, "no data rows")
    texts = [c for c in optional if c in header]
    col = {c: header.index(c) for c in (*numbers, *texts)}
    values = {c: np.empty(len(rows)) for c in numbers}
    text = {c: [] for c in optional}
    for i, (n, row) in enumerate(rows):
        if len(row) != len(header):
            raise InputError(path, f"line {n}: {len(row)} fields, the header has {len(header)}")
        for c in numbers:
            try:
                v = float(row[col[c]])
            except ValueError:
                v = math.nan
            if not math.isfinite(v):
                raise InputError(path, f"line {n}: {c} is not a finite number: {row[col[c]]!r}")
            values[c][i] = v
        for c in texts:
            text[c].append(row[col[c]])
    return values, text


def check_summary(path, s):
    if not isinstance(s, dict):
        raise InputError(path, "not a JSON object")
    for key in ("scenario", "outcome"):
        if not isinstance(s.get(key), str):
            raise InputError(path, f"{key}: missing or not a string")
    for key, nullable in SUMMARY_NUMBERS.items():
        if key not in s:
            raise InputError(path, f"{key}: missing")
        v = s[key]
        if v is None and nullable:
            continue
        finite(path, key, v)


def read_paths(path):
    data = read_json(path)
    if not isinstance(data, list):
        raise InputError(path, "not a JSON list of paths")
    paths = []
    for i, p in enumerate(data):
        w = p.get("waypoints") if isinstance(p, dict) else None
        if w == []:
            continue
        try:
            a = np.asarray(w, dtype=float)
        except (TypeError, ValueError):
            a = np.empty(0)
        if a.ndim != 2 or a.shape[1] != 3 or not np.isfinite(a).all():
            raise InputError(path, f"path {i}: waypoints are not a list of finite [x, y, z]")
        paths.append(a)
    return paths


def vector3(path, what, v):
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        a = np.empty(0)
    if a.shape != (3,) or not np.isfinite(a).all():
        raise InputError(path, f"{what}: not a finite [x, y, z]: {v!r}")
    return a


def finite(path, what, v):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise InputError(path, f"{what}: not a finite number: {v!r}")
    return float(v)


def positive(path, what, v):
    if finite(path, what, v) <= 0:
        raise InputError(path, f"{what}: not a positive number: {v!r}")
    return float(v)


def dig(doc, *keys):
    for k in keys:
        if not isinstance(doc, dict) or k not in doc:
            return None
        doc = doc[k]
    return doc


def read_scenario(path, run):
    try:
        with open(path, encoding="utf-8") as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        raise InputError(path, e.strerror or str(e)) from None
    except (yaml.YAMLError, UnicodeDecodeError) as e:
        raise InputError(path, f"not YAML: {e}") from None
    if not isinstance(doc, dict):
        raise InputError(path, "not a YAML mapping")
    if dig(doc, "start", "pos_W") is not None:
        run.start = vector3(path, "start.pos_W", dig(doc, "start", "pos_W"))
    if dig(doc, "start", "ground_z_m") is not None:
        run.ground_z_m = finite(path, "start.ground_z_m", doc["start"]["ground_z_m"])
    goals = dig(doc, "mission", "goals_W")
    if goals is None and dig(doc, "mission", "goal_W") is not None:
        goals = [doc["mission"]["goal_W"]]
    if goals is not None:
        if not isinstance(goals, list):
            raise InputError(path, "mission.goals_W: not a list")
        run.goals = [vector3(path, f"mission.goals_W[{i}]", g) for i, g in enumerate(goals)]
    for attr, keys in (("goal_radius_m", ("criteria", "goal_radius_m")),
                       ("v_max_x_mps", ("dwa", "v_max_x_mps")),
                       ("period_s", ("dwa", "control_period_s"))):
        if dig(doc, *keys) is not None:
            setattr(run, attr, positive(path, ".".join(keys), dig(doc, *keys)))


# World geometry: every geom becomes a cloud of world-frame points; since MuJoCo geoms are convex
# (meshes collide as their convex hull), a view's silhouette is the hull of the projected cloud.

_theta, _phi = np.meshgrid(np.linspace(0, np.pi, 13), np.linspace(0, 2 * np.pi, 24, False))
SPHERE = np.stack([np.sin(_theta) * np.cos(_phi), np.sin(_theta) * np.sin(_phi),
                   np.cos(_theta)], -1).reshape(-1, 3)
_a = np.linspace(0, 2 * np.pi, 32, False)
CIRCLE = np.stack([np.cos(_a), np.sin(_a), np.zeros_like(_a)], -1)
CORNERS = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], float)


def json_numbers(path, what, v, count):
    if (not isinstance(v, list) or len(v) < count or
            not all(isinstance(x, (int, float)) and math.isfinite(x) for x in v)):
        raise InputError(path, f"{what}: needs {count} finite numbers: {v!r}")
    return np.array(v[:count], dtype=float)


def quat_rotation(path, what, q):
    """The rotation matrix of a MuJoCo quaternion (w, x, y, z)."""
    q = json_numbers(path, what, q, 4)
    if np.linalg.norm(q) == 0:
        raise InputError(path, f"{what}: zero quaternion")
    return Rotation.from_quat(np.roll(q, -1)).as_matrix()  # scipy's order is (x, y, z, w)


def geom_frame_points(path, g, meshes):
    """A world.json geom's points in its frame; None for geoms not drawn (planes)."""
    name = g.get("name", "?")
    kind = g.get("type")
    if kind == "plane":
        return None
    size = json_numbers(path, f"geom {name} size", g.get("size"), 3)
    if kind == "box":
        local = CORNERS * size
    elif kind == "ellipsoid":
        local = SPHERE * size
    elif kind == "sphere":
        local = SPHERE * size[0]
    elif kind == "cylinder":
        local = np.concatenate([CIRCLE * size[0] + [0, 0, s * size[1]] for s in (-1, 1)])
    elif kind == "capsule":
        local = np.concatenate([SPHERE * size[0] + [0, 0, s * size[1]] for s in (-1, 1)])
    elif kind == "mesh":
        m = g.get("mesh")
        if not isinstance(m, int) or not 0 <= m < len(meshes):
            raise InputError(path, f"geom {name}: mesh {m!r} is not in meshes")
        v = meshes[m].get("vertices") if isinstance(meshes[m], dict) else None
        if not isinstance(v, list) or not v or len(v) % 3:
            raise InputError(path, f"geom {name}: mesh {m}: vertices must be x, y, z triples")
        local = json_numbers(path, f"geom {name} mesh {m}", v, len(v)).reshape(-1, 3)
    else:
        raise InputError(path, f"geom {name}: unknown type {kind!r}")
    rot = quat_rotation(path, f"geom {name} quat", g.get("quat"))
    return local @ rot.T + json_numbers(path, f"geom {name} pos", g.get("pos"), 3)


def read_world(path):
    """The obstacles of a run's world.json (report/replay.h's WorldJson): the arena's geoms, the
    static obstacles and the moving ones at their start; the vehicle is left out."""
    doc = read_json(path)
    if not isinstance(doc, dict) or not isinstance(doc.get("geoms"), list):
        raise InputError(path, "not a world.json: no \"geoms\" list")
    meshes = doc.get("meshes") if isinstance(doc.get("meshes"), list) else []
    frames = doc.get("frames") if isinstance(doc.get("frames"), dict) else {}
    geoms = []
    for g in doc["geoms"]:
        if not isinstance(g, dict):
            raise InputError(path, f"geoms: not an object: {g!r}")
        frame = g.get("frame", "world")
        if frame == "vehicle":
            continue
        points = geom_frame_points(path, g, meshes)
        if points is None:
            continue
        body = g.get("body", "")
        if frame == "world":
            geoms.append(Geom(g.get("name", ""), "arena" if body == "arena" else "obstacle",
                              points, body))
        elif frame.startswith("mover:") and frame in frames:
            f = frames[frame]
            pos = json_numbers(path, f"frames.{frame}.pos", f.get("pos"), 3)
            rot = quat_rotation(path, f"frames.{frame}.quat", f.get("quat"))
            geoms.append(Geom(g.get("name", ""), "mover", points @ rot.T + pos,
                              frame[len("mover:"):], pos))
        else:
            raise InputError(path, f"geom {g.get('name', '?')}: frame {frame!r} has no pose")
    return geoms


def world_key(geoms):
    """Identifies a world by its geometry alone (names and the file's comments left out)."""
    return tuple((g.kind, (np.round(g.points, 4) + 0.0).tobytes()) for g in geoms)


def load_run(folder, name):
    def at(file):
        return os.path.join(folder, file)

    summary = read_json(at("summary.json"))
    check_summary(at("summary.json"), summary)
    traj, text = read_csv(at("trajectory.csv"), TRAJ_NUMBERS, optional=("state",))
    back = np.flatnonzero(np.diff(traj["t"]) < 0)
    if len(back):
        raise InputError(at("trajectory.csv"), f"line {back[0] + 3}: t goes back in time")
    states = text["state"]
    run = Run(folder, name, summary, traj, states)
    movers = summary.get("moving_obstacles") or []
    for m in movers if isinstance(movers, list) else []:
        try:
            run.mover_finals[m["name"]] = vector3("", "", m["final_W"])
        except (InputError, KeyError, TypeError):
            warn(f"{at('summary.json')}: moving_obstacles: no name and final_W in {m!r}")

    def optional(file):
        if os.path.isfile(at(file)):
            return at(file)
        warn(f"{at(file)}: missing, its layer is left out")
        return None

    if path := optional("timing.csv"):
        run.timing = read_csv(path, TIMING_NUMBERS)[0]
    if path := optional("paths.json"):
        run.paths = read_paths(path)
    if path := optional("world.json"):
        run.geoms = read_world(path)
    if path := optional("scenario.effective.yaml"):
        read_scenario(path, run)
    return run


def run_folders(paths):
    """The run folders the command-line PATHs name: each a run folder or a suite folder."""
    folders = []
    for p in paths:
        if not os.path.isdir(p):
            raise InputError(p, "no such folder" if not os.path.exists(p) else "not a folder")
        if os.path.exists(os.path.join(p, "summary.json")):
            folders.append(p)
            continue
        subs = sorted(d for d in os.listdir(p) if os.path.isdir(os.path.join(p, d)))
        runs = [os.path.join(p, d) for d in subs
                if os.path.exists(os.path.join(p, d, "summary.json"))]
        if not runs:
            raise InputError(os.path.join(p, "summary.json"),
                             "missing: not a run folder, and no subfolder is one (not a suite)")
        for d in subs:
            if os.path.join(p, d) not in runs:
                warn(f"{os.path.join(p, d)}: no summary.json, skipped")
        folders += runs
    unique, seen = [], set()
    for f in folders:
        real = os.path.realpath(f)
        if real in seen:
            warn(f"{f}: given twice, drawn once")
            continue
        seen.add(real)
        unique.append(os.path.normpath(os.path.abspath(f)))
    return unique


def run_names(folders):
    def safe(s):
        return re.sub(r"[^A-Za-z0-9._-]+", "_", s).strip("._") or "run"

    names = [safe(os.path.basename(f)) for f in folders]
    names = [safe(os.path.basename(os.path.dirname(f)) + "_" + n) if names.count(n) > 1 else n
             for f, n in zip(folders, names)]
    out = []
    for n in names:
        k, m = 2, n
        while m in out:
            m, k = f"{n}_{k}", k + 1
        out.append(m)
    return out


# ---------------------------------------------------------------------------------------------
# Drawing


def hull(points):
    """Convex hull of 2-D points, counter-clockwise; a flat set (a wall seen edge-on, a point)
    gives its extreme points."""
    p = np.unique(np.round(points, 9), axis=0)
    if len(p) >= 3:
        try:
            return p[ConvexHull(p).vertices]  # counter-clockwise in 2-D
        except QhullError:  # collinear
            pass
    return p[[0, -1]] if len(p) else p


def side_view(runs):
    xy = np.concatenate([np.column_stack([r.traj["x"], r.traj["y"]]) for r in runs])
    return SIDE_X if np.ptp(xy[:, 0]) >= np.ptp(xy[:, 1]) else SIDE_Y


def draw_world(ax, runs, view, colours=None):
    """The first run's world: arena walls as outlines, obstacles filled (in the top view the
    higher drawn over the lower), movers dashed at their start and at each run's final place."""
    geoms = runs[0].geoms
    if view == TOP:
        geoms = sorted(geoms, key=lambda g: g.points[:, 2].max())
    for g in geoms:
        poly = hull(g.points[:, view])
        if g.kind == "arena":
            if view != TOP or not g.name.endswith("ceiling"):
                ax.add_patch(Polygon(poly, fill=False, ec=ARENA, lw=0.6, zorder=1))
        elif g.kind == "mover":
            ax.add_patch(Polygon(poly, fc=MOVER, alpha=0.2, ec=MOVER, ls="--", zorder=2))
            for k, r in enumerate(runs):
                if g.body in r.mover_finals:
                    shift = r.mover_finals[g.body] - g.origin
                    colour = colours[k] if colours else MOVER
                    ax.add_patch(Polygon(hull((g.points + shift)[:, view]), fc=MOVER, alpha=0.45,
                                         ls="--", ec=colour, zorder=2))
                    if np.linalg.norm(shift[list(view)]) > 0.05:
                        c = g.points[:, view].mean(0)
                        ax.annotate("", c + shift[list(view)], c, zorder=2, arrowprops=dict(
                            arrowstyle="->", color=colour, ls=":", shrinkA=0, shrinkB=0))
        else:
            ax.add_patch(Polygon(poly, fc=OBSTACLE, alpha=0.6, ec=OBSTACLE, lw=0.8, zorder=2))


def draw_marks(ax, runs, view, colours=None):
    """Global paths (dashed; replaced ones fainter), start and goals (each place marked once)."""
    marked = set()

    def once(kind, p):
        key = (kind, *np.round(p, 3))
        new = key not in marked
        marked.add(key)
        return new

    for k, run in enumerate(runs):
        for i, path in enumerate(run.paths):
            ax.plot(path[:, view[0]], path[:, view[1]], ls="--", lw=1.0, zorder=3,
                    color=colours[k] if colours else "0.2",
                    alpha=1.0 if i == len(run.paths) - 1 else 0.45)
        if run.start is not None and once("start", run.start[list(view)]):
            ax.plot(*run.start[list(view)], "o", ms=8, mfc="white", mec="black", zorder=6)
        for i, g in enumerate(run.goals):
            if not once(f"goal {i}", g[list(view)]):
                continue
            if run.goal_radius_m:
                ax.add_patch(Circle(g[list(view)], run.goal_radius_m, fc=GOAL, alpha=0.2,
                                    zorder=2))
            ax.plot(*g[list(view)], "*", ms=14, color=GOAL, mec="darkgreen", zorder=6)
            if len(run.goals) > 1:
                ax.annotate(str(i + 1), g[list(view)], xytext=(6, 6), textcoords="offset points",
                            fontsize=8, color="darkgreen")


def flight_line(run, view, **kwargs):
    p = np.column_stack([run.traj["xyz"[view[0]]], run.traj["xyz"[view[1]]]])
    return LineCollection(np.stack([p[:-1], p[1:]], 1), capstyle="round", zorder=4, **kwargs)


def view_limits(runs, view):
    """Limits (lo, hi) around the flights, marks and obstacles (the arena's walls too, side
    views from the ground up), widened to an aspect ratio between MIN_RATIO and MAX_RATIO."""
    pts = [np.column_stack([r.traj["xyz"[view[0]]], r.traj["xyz"[view[1]]]]) for r in runs]
    for r in runs:
        pts += [p[:, view] for p in r.paths] + [np.array([g[list(view)]]) for g in r.goals]
        if r.start is not None:
            pts.append(np.array([r.start[list(view)]]))
    pts += [g.points[:, view] for g in runs[0].geoms if g.kind != "arena"]
    pts = np.concatenate(pts)
    lo, hi = pts.min(0) - 0.25, pts.max(0) + 0.25
    arena = [g.points[:, view] for g in runs[0].geoms if g.kind == "arena"]
    if arena:
        arena = np.concatenate(arena)
        axes = [0, 1] if view == TOP else [0]
        lo[axes] = np.minimum(lo, arena.min(0) - 0.05)[axes]
        hi[axes] = np.maximum(hi, arena.max(0) + 0.05)[axes]
    if view != TOP:
        lo[1] = min(lo[1], runs[0].ground_z_m - 0.1)
    bottom = lo[1]
    mid, span = (lo + hi) / 2, np.maximum(hi - lo, 1.0)
    span = np.maximum(span, [span[1] * MIN_RATIO, span[0] / MAX_RATIO])
    lo, hi = mid - span / 2, mid + span / 2
    if view != TOP:  # the ground stays at the bottom: widen upwards
        lo[1], hi[1] = bottom, bottom + span[1]
    return lo, hi


def setup_view(ax, runs, view, lo, hi):
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal", adjustable="box")
    if view != TOP:
        ax.axhline(runs[0].ground_z_m, color="0.35", lw=0.8, zorder=1)
    h, v = "xyz"[view[0]], "xyz"[view[1]]
    ax.set_xlabel(f"{h} (m)")
    ax.set_ylabel(f"{v} (m)")
    ax.set_title(f"{'top' if view == TOP else 'side'} view ({h}-{v})", fontsize=10)
    ax.grid(alpha=0.25)


def views_figure(runs, title, colours=None):
    """Top and side views of one run (coloured by v_x) or several (one colour each)."""
    views = (TOP, side_view(runs))
    limits = [view_limits(runs, v) for v in views]
    ratios = [(hi[0] - lo[0]) / (hi[1] - lo[1]) for lo, hi in limits]
    handles = [Line2D([], [], ls="--", color="0.2",
                      label="global paths" if colours else "global path"),
               Line2D([], [], marker="o", ls="none", mfc="white", mec="black", label="start"),
               Line2D([], [], marker="*", ls="none", ms=12, color=GOAL, mec="darkgreen",
                      label="goal")]
    if any(g.kind == "obstacle" for g in runs[0].geoms):
        handles.append(Patch(fc=OBSTACLE, alpha=0.6, label="obstacle"))
    if any(g.kind == "mover" for g in runs[0].geoms):
        handles.append(Patch(fc=MOVER, alpha=0.3, ec=MOVER, ls="--",
                             label="moving obstacle (start, final)"))
    if colours:
        handles = [Line2D([], [], color=c, lw=2, label=r.name)
                   for r, c in zip(runs, colours)] + handles
    else:
        handles.insert(0, Line2D([], [], color=SPEED_CMAP(0.7), lw=2.5, label="flown (true)"))
    ncol = min(len(handles), 7)
    # Layout in inches: margins, the two panels (same height, widths by their ratios), and the
    # colour bar; the legend in rows below.
    left, gap, right = 0.75, 0.85, 0.35 if colours else 1.25
    bottom, top = 0.6 + 0.27 * math.ceil(len(handles) / ncol), 0.6
    h = min(3.4, (FIGURE_MAX_W - left - gap - right) / sum(ratios))
    width, height = left + gap + right + h * sum(ratios), bottom + h + top
    fig = plt.figure(figsize=(width, height), dpi=DPI)
    norm = speed_norm(runs)
    x = left
    for view, (lo, hi), ratio in zip(views, limits, ratios):
        ax = fig.add_axes((x / width, bottom / height, h * ratio / width, h / height))
        x += h * ratio + gap
        draw_world(ax, runs, view, colours)
        draw_marks(ax, runs, view, colours)
        for i, r in enumerate(runs):
            if colours:
                ax.add_collection(flight_line(r, view, colors=colours[i], lw=2.0))
            else:
                ax.add_collection(flight_line(r, view, cmap=SPEED_CMAP, norm=norm,
                                              array=(r.traj["vx"][:-1] + r.traj["vx"][1:]) / 2,
                                              lw=2.5))
        setup_view(ax, runs, view, lo, hi)
    if not colours:
        cax = fig.add_axes(((x - gap + 0.2) / width, bottom / height, 0.15 / width, h / height))
        fig.colorbar(plt.cm.ScalarMappable(norm, SPEED_CMAP), cax=cax,
                     label="executed $v_x$ (m/s)")
    fig.legend(handles=handles, loc="lower center", ncol=ncol, fontsize=8, frameon=False,
               bbox_to_anchor=(0.5, 0.02))
    fig.suptitle(title, fontsize=11, y=1 - 0.12 / height, va="top")
    return fig


def speed_norm(runs):
    vx = np.concatenate([r.traj["vx"] for r in runs])
    vmax = max([vx.max()] + [r.v_max_x_mps for r in runs if r.v_max_x_mps])
    return Normalize(min(0.0, vx.min()), vmax if vmax > 0 else 1.0)


def trajectory_figure(run):
    s, t = run.summary, run.summary["time_to_goal_s"]
    title = (f"{run.name}: {s['outcome']}" + (f" ({s['verdict']})" if s.get("verdict") else "") +
             (f", goal reached in {t:.1f} s" if t is not None else ""))
    return views_figure([run], title)


def shade_states(ax, t, states):
    """Light spans over the cycles the navigator was not tracking (emergency brakes in red)."""
    labels = []
    dt = np.diff(t).mean() if len(t) > 1 else 0.1
    k = 0
    while k < len(states):
        j = k
        while j + 1 < len(states) and states[j + 1] == states[k]:
            j += 1
        if states[k] != "tracking":
            brake = states[k] == "emergency_brake"
            label = "emergency brake" if brake else "not tracking"
            ax.axvspan(t[k], t[j] + dt, color="#f4b6b6" if brake else "0.9", lw=0,
                       label=None if label in labels else label, zorder=0)
            labels.append(label)
        k = j + 1


def velocity_figure(run):
    t = run.traj["t"]
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(8, 7.2), dpi=DPI)
    rows = ((r"$v_x$ (m/s)", "cmd_vx", "vx"), (r"$v_z$ (m/s)", "cmd_vz", "vz"),
            (r"$\omega_z$ (rad/s)", "cmd_wz", "wz"), (r"$v_y$ (m/s)", None, "vy"))
    for ax, (label, cmd, executed) in zip(axes, rows):
        shade_states(ax, t, run.states)
        if cmd:
            ax.step(t, run.traj[cmd], where="post", color=COMMANDED, lw=1.2,
                    label="commanded (DWA-3D)")
        ax.plot(t, run.traj[executed], color=EXECUTED, lw=1.2, label="executed")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="lower right", ncol=4, fontsize=8, framealpha=0.9)
    axes[-1].set_xlabel("t (s)")
    if t[-1] > t[0]:
        axes[-1].set_xlim(t[0], t[-1])
    fig.suptitle(f"{run.name}: commanded and executed velocities (heading frame)", fontsize=11)
    fig.tight_layout()
    return fig


def stage_samples(timing):
    """Cycle times in ms per stage (cycles where the stage ran) and in total per cycle."""
    out = {label: timing[key][timing[key] > 0] * 1e3 for label, key in STAGES}
    total = sum(timing[key] for _, key in STAGES)
    out["total per cycle"] = total[total > 0] * 1e3
    return out


def whisker_top(s):
    q1, q3 = np.percentile(s, [25, 75])
    return s[s <= q3 + 1.5 * (q3 - q1)].max()


def box_plot(ax, series, periods):
    """Box plots of [(samples in ms, position, colour, width)] and the navigator periods; the
    y axis reaches the highest whisker, the points above it are counted at the top."""
    top = 1.15 * max([whisker_top(s) for s, *_ in series if len(s)] + [max(periods) * 1e3])
    for s, p, colour, width in series:
        if not len(s):
            ax.text(p, 0, "not run", ha="center", va="bottom", fontsize=8, color="0.4")
            continue
        ax.boxplot([s], positions=[p], widths=width, patch_artist=True, showmeans=True,
                   manage_ticks=False, boxprops=dict(facecolor=colour, alpha=0.7),
                   medianprops=dict(color="black"),
                   meanprops=dict(marker="^", mfc="white", mec="black", ms=5),
                   flierprops=dict(marker=".", ms=3, mec="0.3"))
        above = s[s > top]
        if len(above):
            ax.annotate(f"{len(above)} above\nmax {above.max():.0f}", (p, top), xytext=(0, -2),
                        textcoords="offset points", ha="center", va="top", fontsize=7,
                        color="0.3")
    for period in sorted(set(periods)):
        ax.axhline(period * 1e3, color="tab:red", ls="--", lw=1,
                   label=f"navigator period ({period * 1e3:g} ms)")
    ax.set_ylim(0, top)
    ax.set_ylabel("cycle time (ms)")
    ax.grid(axis="y", alpha=0.3)


def cycle_times_figure(run):
    samples = stage_samples(run.timing)
    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=DPI)
    box_plot(ax, [(v, i, "tab:blue", 0.5) for i, v in enumerate(samples.values())],
             [run.period_s])
    ax.set_xticks(range(len(samples)))
    ax.set_xticklabels([f"{k}\n(n = {len(v)})" for k, v in samples.items()], fontsize=9)
    ax.set_xlim(-0.6, len(samples) - 0.4)
    ax.legend(loc="lower right", bbox_to_anchor=(1, 1), fontsize=8, frameon=False)
    ax.set_title(f"{run.name}: cycle time per stage", fontsize=10, loc="left")
    fig.tight_layout()
    return fig


def cycle_times_all_figure(runs):
    runs = [r for r in runs if r.timing is not None]
    dwa = [stage_samples(r.timing)["DWA-3D"] for r in runs]
    total = [stage_samples(r.timing)["total per cycle"] for r in runs]
    n = len(runs)
    fig, ax = plt.subplots(figsize=(float(np.clip(0.9 * n + 2.5, 6.4, 16)), 4.6), dpi=DPI)
    box_plot(ax, [(s, i - 0.19, "tab:purple", 0.34) for i, s in enumerate(dwa)] +
             [(s, i + 0.19, "tab:gray", 0.34) for i, s in enumerate(total)],
             [r.period_s for r in runs])
    ax.set_xticks(range(n))
    ax.set_xticklabels([r.name for r in runs], rotation=30 if n > 3 else 0,
                       ha="right" if n > 3 else "center", fontsize=9)
    ax.set_xlim(-0.6, n - 0.4)
    ax.legend(handles=[Patch(fc="tab:purple", alpha=0.7, label="DWA-3D"),
                       Patch(fc="tab:gray", alpha=0.7, label="total per cycle")] +
              ax.get_legend_handles_labels()[0], loc="lower right", bbox_to_anchor=(1, 1),
              ncol=3, fontsize=8, frameon=False)
    ax.set_title("cycle time per run", fontsize=10, loc="left")
    fig.tight_layout()
    return fig


def table_rows(runs):
    rows = []
    for r in runs:
        s = r.summary
        rows.append({key: r.name if key == "run" else s.get(key) for key, _, _ in TABLE})
    return rows


def cell(v, digits):
    if v is None:
        return "-"
    return f"{v:.{digits}f}" if digits is not None else str(v)


def comparison_md(runs):
    head = [label for _, label, _ in TABLE]
    lines = ["# Run comparison", "",
             "T: time to goal (from the end of the initial hover; - where no goal was reached), "
             "Dist.: flown path length, Mean vel. xy: mean horizontal speed, Min clearance: "
             "least true distance to any geom.", "",
             "| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    for row in table_rows(runs):
        lines.append("| " + " | ".join(cell(row[k], d) for k, _, d in TABLE) + " |")
    return "\n".join(lines) + "\n"


def comparison_csv(runs):
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow([key for key, _, _ in TABLE])
    for row in table_rows(runs):
        w.writerow(["" if row[k] is None else repr(row[k]) if isinstance(row[k], float)
                    else row[k] for k, _, _ in TABLE])
    return out.getvalue()


def comparison_figure(runs):
    rows = table_rows(runs)
    texts = [[label for _, label, _ in TABLE]] + [[cell(row[k], d) for k, _, d in TABLE]
                                                   for row in rows]
    widths = [max(len(t[j]) for t in texts) + 2 for j in range(len(TABLE))]
    chars = sum(widths)
    fig, ax = plt.subplots(figsize=(0.07 * chars + 0.2, 0.22 * (len(rows) + 1) + 0.2), dpi=DPI)
    ax.axis("off")
    table = ax.table(texts[1:], colLabels=texts[0], cellLoc="center", bbox=(0, 0, 1, 1),
                     colWidths=[w / chars for w in widths])
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    for i, row in enumerate(rows, start=1):
        good = row["verdict"] == "pass" if row.get("verdict") else row["outcome"] == "success"
        for j in range(len(TABLE)):
            table[i, j].set_facecolor("#e3f2e1" if good else "#f8dcdc")
    for j in range(len(TABLE)):
        table[0, j].set_facecolor("0.88")
    fig.subplots_adjust(0.01, 0.01, 0.99, 0.99)
    return fig


def png(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def render(runs):
    """Every output file as (name, bytes), rendered before anything is written."""
    out = []
    for r in runs:
        out.append((f"{r.name}.trajectory.png", png(trajectory_figure(r))))
        out.append((f"{r.name}.velocity.png", png(velocity_figure(r))))
        if r.timing is not None:
            out.append((f"{r.name}.cycle_times.png", png(cycle_times_figure(r))))
    if any(r.timing is not None for r in runs):
        out.append(("cycle_times.png", png(cycle_times_all_figure(runs))))
    groups = {}
    for r in runs:
        groups.setdefault(world_key(r.geoms), []).append(r)
    groups = [g for g in groups.values() if len(g) > 1]
    for g in groups:
        colours = [plt.get_cmap("tab10")(i % 10) for i in range(len(g))]
        name = "trajectories.png" if len(groups) == 1 else f"trajectories.{g[0].name}.png"
        title = f"{len(g)} runs sharing one world"
        out.append((name, png(views_figure(g, title, colours))))
    out.append(("comparison.md", comparison_md(runs).encode()))
    out.append(("comparison.csv", comparison_csv(runs).encode()))
    out.append(("comparison.png", png(comparison_figure(runs))))
    return out


def write_all(folder, files):
    umask = os.umask(0)
    os.umask(umask)
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as e:
        raise InputError(folder, f"cannot create the folder: {e.strerror or e}") from None
    written = []
    for name, data in files:
        target = os.path.join(folder, name)
        try:
            fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=folder)
            try:
                with os.fdopen(fd, "wb") as f:
                    f.write(data)
                os.chmod(tmp, 0o666 & ~umask)
                os.replace(tmp, target)
            except BaseException:
                os.unlink(tmp)
                raise
        except OSError as e:
            raise InputError(target, f"cannot write: {e.strerror or e}") from None
        written.append(target)
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Figures (trajectories, velocities, cycle times) and a comparison table "
                    "for dwa3d-sim run and suite folders.")
    parser.add_argument("paths", nargs="+", metavar="PATH", help="a run folder or a suite folder")
    parser.add_argument("--out", required=True, metavar="FIGDIR", help="folder for the figures")
    args = parser.parse_args(argv)
    try:
        folders = run_folders(args.paths)
        runs = [load_run(f, n) for f, n in zip(folders, run_names(folders))]
        written = write_all(args.out, render(runs))
    except InputError as e:
        print(f"figures.py: {e}", file=sys.stderr)
        return 2
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
