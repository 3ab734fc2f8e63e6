#!/usr/bin/env python3
"""ctest figures.from_fresh_run: tools/figures.py on a run flown by this test.

    test_figures.py BIN_DIR SOURCE_DIR WORK_DIR

Flies tests/data/figures/short_wall.yaml with BIN_DIR/dwa3d-sim run into WORK_DIR/run (exit 0
or 1, a pass or a fail, are both fine), then runs tools/figures.py on that run folder and on a
suite-like folder holding two copies of it, and checks: the PNGs expected exist, are PNGs, are
not blank and are small; comparison.csv holds summary.json's numbers; bad input exits 2, names
the bad file and writes nothing. WORK_DIR is emptied first and kept afterwards for a look.
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import unittest

import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402

BIN_DIR, SOURCE_DIR, WORK_DIR = sys.argv[1:4] if len(sys.argv) >= 4 else (None, None, None)
FIGURES = os.path.join(SOURCE_DIR or ".", "tools", "figures.py")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
MAX_PNG_BYTES = 150_000
PER_RUN = ("trajectory.png", "velocity.png", "cycle_times.png")
TOGETHER = ("cycle_times.png", "comparison.md", "comparison.csv", "comparison.png")
NUMBERS = ("time_to_goal_s", "path_length_m", "mean_speed_xy_mps", "min_clearance_m")


def work(*parts):
    return os.path.join(WORK_DIR, *parts)


def figures(*args):
    return subprocess.run([sys.executable, FIGURES, *args], capture_output=True, text=True,
                          timeout=120)


class FiguresFromFreshRun(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        shutil.rmtree(WORK_DIR, ignore_errors=True)
        os.makedirs(WORK_DIR)
        scenario = os.path.join(SOURCE_DIR, "tests", "data", "figures", "short_wall.yaml")
        r = subprocess.run([os.path.join(BIN_DIR, "dwa3d-sim"), "run", scenario, "--out",
                            work("run")], capture_output=True, text=True, timeout=120)
        if r.returncode not in (0, 1):
            raise AssertionError(f"dwa3d-sim run exited {r.returncode}:\n{r.stdout}{r.stderr}")
        with open(work("run", "summary.json")) as f:
            cls.summary = json.load(f)
        # A suite-like folder: two run folders (one world, so an overlay), a folder that is
        # not a run (skipped) and the suite's own files.
        for name in ("short_wall", "short_wall_again"):
            shutil.copytree(work("run"), work("suite", name))
        os.makedirs(work("suite", "not_a_run"))
        with open(work("suite", "suite.json"), "w") as f:
            f.write("[]\n")

    def check_outputs(self, result, out, names, overlay):
        self.assertEqual(result.returncode, 0, result.stderr)
        expected = {f"{n}.{suffix}" for n in names for suffix in PER_RUN} | set(TOGETHER)
        if overlay:
            expected.add("trajectories.png")
        self.assertEqual(set(os.listdir(out)), expected)  # no temporary files left either
        self.assertEqual(set(result.stdout.split()), {os.path.join(out, f) for f in expected})
        for f in sorted(expected):
            if f.endswith(".png"):
                self.check_png(os.path.join(out, f))

    def check_png(self, path):
        with open(path, "rb") as f:
            data = f.read()
        self.assertEqual(data[:8], PNG_SIGNATURE, path)
        self.assertLess(len(data), MAX_PNG_BYTES, path)
        pixels = matplotlib.image.imread(path)
        self.assertGreater(min(pixels.shape[:2]), 40, path)
        self.assertGreater(float(pixels[..., :3].std()), 0.03, f"{path} looks blank")

    def check_comparison(self, path, runs):
        with open(path, newline="") as f:
            rows = {row["run"]: row for row in csv.DictReader(f)}
        self.assertEqual(set(rows), set(runs))
        for run in runs:
            row = rows[run]
            for key in ("scenario", "outcome", "verdict"):
                self.assertEqual(row[key], self.summary[key], key)
            self.assertEqual(int(row["seed"]), self.summary["seed"])
            for key in NUMBERS:
                want = self.summary[key]
                if want is None:
                    self.assertEqual(row[key], "", key)
                else:
                    self.assertTrue(math.isclose(float(row[key]), want, rel_tol=1e-12), key)

    def test_run_folder(self):
        r = figures(work("run"), "--out", work("fig_run"))
        self.check_outputs(r, work("fig_run"), ["run"], overlay=False)
        self.check_comparison(work("fig_run", "comparison.csv"), ["run"])
        with open(work("fig_run", "comparison.md")) as f:
            self.assertIn(f"| run | {self.summary['scenario']} |", f.read())

    def test_suite_folder(self):
        r = figures(work("suite"), "--out", work("fig_suite"))
        runs = ["short_wall", "short_wall_again"]
        self.check_outputs(r, work("fig_suite"), runs, overlay=True)
        self.check_comparison(work("fig_suite", "comparison.csv"), runs)
        self.assertIn("not_a_run: no summary.json, skipped", r.stderr)

    def check_bad(self, paths, bad_file, reason=""):
        out = work("fig_bad")
        shutil.rmtree(out, ignore_errors=True)
        r = figures(*paths, "--out", out)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn(f"figures.py: {bad_file}: {reason}", r.stderr)
        self.assertEqual(r.stdout, "")
        self.assertFalse(os.path.exists(out), "output written for bad input")

    def test_not_a_folder(self):
        self.check_bad([work("no_such_run")], work("no_such_run"), "no such folder")

    def test_not_a_run_or_suite(self):
        os.makedirs(work("empty", "sub"), exist_ok=True)
        self.check_bad([work("empty")], work("empty", "summary.json"))

    def test_malformed_summary(self):
        shutil.copytree(work("run"), work("bad_summary"))
        with open(work("bad_summary", "summary.json"), "w") as f:
            f.write('{"outcome": "success",\n')
        # The good run first: nothing is written for it either.
        self.check_bad([work("run"), work("bad_summary")], work("bad_summary", "summary.json"),
                       "not JSON")

    def test_non_finite_trajectory(self):
        shutil.copytree(work("run"), work("bad_trajectory"))
        path = work("bad_trajectory", "trajectory.csv")
        with open(path) as f:
            lines = f.read().splitlines()
        fields = lines[3].split(",")
        fields[lines[0].split(",").index("vx")] = "nan"
        lines[3] = ",".join(fields)
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        self.check_bad([work("bad_trajectory")], path, "line 4: vx is not a finite number")

    def test_world_comes_from_world_json(self):
        # The wall of short_wall.yaml (1.5 m along y, 0.3 m along x, 1 m high, at the origin)
        # and the arena, read from the run's world.json (no MJCF parser in figures.py).
        sys.path.insert(0, os.path.dirname(FIGURES))
        import figures as fig
        geoms = fig.read_world(work("run", "world.json"))
        walls = [g for g in geoms if g.kind == "obstacle" and g.name.startswith("wall")]
        self.assertTrue(walls, [g.name for g in geoms])
        points = [p for g in walls for p in g.points]
        lo, hi = [min(p[i] for p in points) for i in range(3)], [max(p[i] for p in points)
                                                               for i in range(3)]
        for got, want in zip(lo + hi, [-0.15, -0.75, 0.0, 0.15, 0.75, 1.0]):
            self.assertAlmostEqual(got, want, places=6)
        self.assertTrue(any(g.kind == "arena" for g in geoms))
        self.assertFalse(any(g.kind == "mover" for g in geoms))

    def test_hull_and_rotation_are_scipy_s(self):
        sys.path.insert(0, os.path.dirname(FIGURES))
        import figures as fig
        import numpy as np
        square = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5], [0.2, 0.7]])
        h = fig.hull(square)
        self.assertEqual(sorted(map(tuple, h.tolist())), [(0, 0), (0, 1), (1, 0), (1, 1)])
        area = 0.5 * sum(h[i - 1][0] * h[i][1] - h[i][0] * h[i - 1][1] for i in range(len(h)))
        self.assertAlmostEqual(area, 1.0)  # counter-clockwise: positive
        flat = fig.hull(np.array([[0, 0], [2, 0], [1, 0]]))  # a wall seen edge-on
        self.assertEqual(flat.tolist(), [[0, 0], [2, 0]])
        yaw = 0.7  # MuJoCo's (w, x, y, z) about z
        r = fig.quat_rotation("t", "q", [math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)])
        want = [[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1]]
        for got_row, want_row in zip(r.tolist(), want):
            for got, w in zip(got_row, want_row):
                self.assertAlmostEqual(got, w, places=12)
        with self.assertRaises(fig.InputError):
            fig.quat_rotation("t", "q", [0, 0, 0, 0])

    def test_missing_trajectory(self):
        shutil.copytree(work("run"), work("no_trajectory"))
        os.remove(work("no_trajectory", "trajectory.csv"))
        self.check_bad([work("no_trajectory")], work("no_trajectory", "trajectory.csv"))

    def test_bad_input_leaves_existing_output_alone(self):
        out = work("fig_kept")
        os.makedirs(out)
        with open(os.path.join(out, "keep.txt"), "w") as f:
            f.write("kept\n")
        r = figures(work("no_such_run"), "--out", out)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(os.listdir(out), ["keep.txt"])


if __name__ == "__main__":
    if WORK_DIR is None:
        sys.exit("usage: test_figures.py BIN_DIR SOURCE_DIR WORK_DIR")
    unittest.main(argv=sys.argv[:1], verbosity=2)
