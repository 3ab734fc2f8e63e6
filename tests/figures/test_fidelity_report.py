#!/usr/bin/env python3
"""ctest figures.fidelity_report: tools/fidelity_report.py on a sweep folder made up here.

    test_fidelity_report.py SOURCE_DIR WORK_DIR

The folder holds what `dwa3d-sim sweep` writes for a few runs (manifest.json, and per run
result.json, summary.json, trajectory.csv) with known numbers, so each cell of the report is
known: medians, ranges, ratios and verdicts, the claims counted from trajectories, the runs that
did not succeed, experiments not flown, and bad input (exit 2, nothing written).
"""
import json
import os
import shutil
import subprocess
import sys
import unittest

SOURCE_DIR, WORK_DIR = sys.argv[1:3] if len(sys.argv) >= 3 else (".", "/tmp/fidelity_test")
REPORT = os.path.join(SOURCE_DIR, "tools", "fidelity_report.py")
COLUMNS = ("t,x,y,z,roll,pitch,yaw,est_x,est_y,est_z,est_yaw,cmd_vx,cmd_vz,cmd_wz,vx,vy,vz,wz,"
           "subgoal_x,subgoal_y,subgoal_z,clearance,state")


def dump(value, path):
    with open(path, "w") as f:
        json.dump(value, f)


def write_run(sweep, index, scenario, seed, published, summary, rows):
    """One run folder; rows: dicts of trajectory columns (missing ones 0), 'state' tracking."""
    run_id = f"{index:04d}-{scenario}-s{seed}"
    folder = os.path.join(sweep, "runs", run_id)
    os.makedirs(folder)
    result = {"id": run_id, "status": "pass" if summary["outcome"] == "success" else "fail",
              "run": {"index": index, "scenario": f"../{scenario}.yaml", "seed": seed,
                      "params": [["dwa.as_published", "true" if published else "false"]]},
              "metrics": {"dwa3d_median_s": 0.004}}
    dump(result, os.path.join(folder, "result.json"))
    dump(summary, os.path.join(folder, "summary.json"))
    with open(os.path.join(folder, "trajectory.csv"), "w") as f:
        f.write(COLUMNS + "\n")
        f.write(",".join("0" for _ in COLUMNS.split(",")[:-1]) + ",waiting_for_map\n")
        for r in rows:
            f.write(",".join(str(r.get(c, 0.0)) for c in COLUMNS.split(",")[:-1]) +
                    ",tracking\n")


def make_sweep():
    sweep = os.path.join(WORK_DIR, "sweep")
    shutil.rmtree(WORK_DIR, ignore_errors=True)
    os.makedirs(os.path.join(sweep, "runs"))
    dump({"program_version": "0.1.0+git.test"}, os.path.join(sweep, "manifest.json"))
    i = 0
    # The hall: default 45..53 s (median 49: ratio 49 / 49.5), as published 100 s each, one of
    # them a collision.
    for seed, t in enumerate((45.0, 47.0, 49.0, 51.0, 53.0), start=1):
        for published in (False, True):
            outcome = "collision" if published and seed == 3 else "success"
            s = {"outcome": outcome, "time_to_goal_s": 100.0 if published else t,
                 "path_length_m": 12.6, "mean_speed_xy_mps": 0.255, "contacts": 0,
                 "sim_time_s": t + 1, "avoidance": []}
            write_run(sweep, i, "faster_hall", seed, published, s, [{"t": 1.0}, {"t": 2.0}])
            i += 1
    # Narrow gaps, default only: the strongest right turn at t = 21 s after navigation starts
    # (t = 1 s here), v_x dropping from 0.5 to 0.2 there, then at most 0.42 m/s.
    for seed in range(1, 6):
        rows = []
        for k in range(0, 400):
            t = 1.0 + 0.1 * k
            nav_t = t - 1.0
            rows.append({"t": t, "x": -2.0 + 0.01 * k, "wz": -0.8 if abs(nav_t - 21.0) < 1e-9 else 0.0,
                         "vx": 0.2 if 21.0 <= nav_t <= 22.0 else (0.5 if nav_t < 21.0 else 0.42)})
        write_run(sweep, i, "narrow_gaps", seed, False,
                  {"outcome": "success", "time_to_goal_s": 39.0, "contacts": 0,
                   "sim_time_s": 41.0, "avoidance": []}, rows)
        i += 1
    # The continuing robot: starts at t = 2 s (simulated) from y = -1.6 m at 0.3 m/s; the drone
    # crosses x = 0.6 m at navigation time 10 s (simulated 11 s; the robot at y = 1.1 m) at
    # y = 0.5 (behind it) in seeds 1-4 and y = 1.5 (in front) in seed 5.
    for seed in range(1, 6):
        y = 0.5 if seed < 5 else 1.5
        rows = [{"t": 1.0 + 0.5 * k, "x": -2.4 + 0.15 * k, "y": y if k >= 20 else 0.0}
                for k in range(0, 41)]
        write_run(sweep, i, "moving_obstacle_continue", seed, False,
                  {"outcome": "success", "time_to_goal_s": 20.0, "contacts": 0,
                   "sim_time_s": 21.0, "avoidance": [],
                   "moving_obstacles": [{"name": "robot", "start_t_s": 2.0, "stopped": True,
                                         "final_W": [0.6, 2.4, 0.8]}]}, rows)
        i += 1
    return sweep


def run_report(*args):
    return subprocess.run([sys.executable, REPORT, *args], capture_output=True, text=True,
                          timeout=120)


def section(text, title):
    start = text.index("## " + title)
    end = text.find("\n## ", start + 1)
    return text[start:end if end >= 0 else len(text)]


def row(text, title, figure):
    for line in section(text, title).splitlines():
        if line.startswith("| " + figure + " |"):
            return [c.strip() for c in line.strip("|").split("|")]
    raise AssertionError(f"no row '{figure}' under '{title}'")


class FidelityReport(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.sweep = make_sweep()
        cls.out = os.path.join(WORK_DIR, "fidelity.md")
        p = run_report(cls.sweep, "--out", cls.out, "--command", "the test")
        if p.returncode != 0:
            raise AssertionError(p.stderr)
        with open(cls.out) as f:
            cls.text = f.read()

    def test_numbers_medians_ranges_ratios_and_verdicts(self):
        r = row(self.text, "FASTER scene 2", "time to goal (s)")
        # figure, paper, default, ratio, verdict, as published, ratio, verdict
        self.assertEqual(r[2], "49 [45, 53]")
        self.assertEqual(r[3], f"{49 / 49.5:.2f}")
        self.assertEqual(r[4], "within 20 %")
        self.assertEqual(r[5], "100 [100, 100] (4 of 5 runs)")  # the collision has no time
        self.assertEqual(r[7], "off")
        self.assertIn("49.0 s", r[1])  # the paper's words are quoted

    def test_claims_are_counted_per_run(self):
        self.assertEqual(row(self.text, "FASTER scene 2", "outcome")[5:8], ["4 of 5 runs", "",
                                                                          "partly"])
        self.assertEqual(row(self.text, "Moving obstacle that keeps", "passes behind the robot")[2],
                         "4 of 5 runs")
        r = row(self.text, "Narrow gaps",
                "time of the strongest right rotation near the hidden column (s)")
        self.assertEqual(r[2:5], ["21 [21, 21]", "1.00", "within 20 %"])
        self.assertEqual(row(self.text, "Narrow gaps", "slows down at that rotation")[4], "holds")
        self.assertEqual(row(self.text, "Narrow gaps", "highest v_x after it (m/s)")[2],
                         "0.42 [0.42, 0.42]")

    def test_what_was_not_flown_or_did_not_succeed_is_named(self):
        self.assertEqual(row(self.text, "Narrow gaps", "outcome")[5], "not flown")
        self.assertEqual(row(self.text, "Warehouse", "outcome")[2], "not flown")
        self.assertIn("`0005-faster_hall-s3` (collision)", section(self.text, "FASTER scene 2"))
        self.assertIn("0.1.0+git.test", self.text)
        self.assertIn("the test", self.text)

    def test_a_folder_without_a_sweep_exits_2_and_writes_nothing(self):
        out = os.path.join(WORK_DIR, "bad.md")
        p = run_report(os.path.join(WORK_DIR, "nothing_here"), "--out", out)
        self.assertEqual(p.returncode, 2)
        self.assertIn("nothing_here", p.stderr)
        self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
