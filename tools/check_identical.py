#!/usr/bin/env python3
"""Flies scenarios with the fast paths and with the reference paths and checks that every output
the simulation decides is byte-identical: trajectory.csv, paths.json and the simulated fields of
summary.json (everything but the wall-clock timings and the real-time factor).

    tools/check_identical.py [SCENARIO.yaml ...] [--sim build/bin/dwa3d-sim] [-j 2] [--out DIR]
                             [--set KEY=VALUE ...]

Default: every scenario in scenarios/. Exit 0 when all are identical, 1 when one differs, 2 on bad
input. The reference paths are the --set keys in REFERENCE below.
"""
import argparse
import concurrent.futures
import json
import pathlib
import shutil
import subprocess
import sys
import tempfile

REFERENCE = ["planner.map.insertion=octomap", "dwa.cast_backend=octomap",
             "planner.global.nearest_neighbors=gnat",
             "planner.global.delay_collision_checks=true"]
# summary.json fields measured on the wall clock: never part of the comparison.
WALL_CLOCK_FIELDS = {"real_time_factor", "cycle_time_s", "loop_time_s", "peak_memory_mb",
                     "snapshots", "video"}
ROOT = pathlib.Path(__file__).resolve().parent.parent


def fly(sim, scenario, out, sets):
    cmd = [str(sim), "run", str(scenario), "--out", str(out)]
    for kv in sets:
        cmd += ["--set", kv]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if proc.returncode not in (0, 1):
        raise RuntimeError(f"{' '.join(cmd)} exited {proc.returncode}: {proc.stderr.strip()}")
    return out


def simulated(summary_file):
    s = json.loads(summary_file.read_text())
    return {k: v for k, v in s.items() if k not in WALL_CLOCK_FIELDS}


def compare(sim, scenario, work, sets):
    name = scenario.stem
    fast = fly(sim, scenario, work / f"{name}.fast", sets)
    ref = fly(sim, scenario, work / f"{name}.reference", sets + REFERENCE)
    row = {"scenario": name}
    for f in ("trajectory.csv", "paths.json"):
        row[f] = (fast / f).read_bytes() == (ref / f).read_bytes()
    row["summary.json"] = simulated(fast / "summary.json") == simulated(ref / "summary.json")
    fs, rs = (json.loads((d / "summary.json").read_text()) for d in (fast, ref))
    row["outcome"] = fs["outcome"]
    row["rtf_fast"] = fs.get("real_time_factor", 0.0)
    row["rtf_reference"] = rs.get("real_time_factor", 0.0)
    row["rows"] = (fast / "trajectory.csv").read_text().count("\n") - 1
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenarios", nargs="*", type=pathlib.Path)
    ap.add_argument("--sim", type=pathlib.Path, default=ROOT / "build" / "bin" / "dwa3d-sim")
    ap.add_argument("-j", type=int, default=1, help="scenarios flown at once (one core each)")
    ap.add_argument("--out", type=pathlib.Path, help="keep the runs here (default: a temp dir)")
    ap.add_argument("--set", action="append", default=[], help="KEY=VALUE for both modes")
    a = ap.parse_args()
    scenarios = a.scenarios or sorted((ROOT / "scenarios").glob("*.yaml"))
    for s in scenarios:
        if not s.is_file():
            print(f"check_identical: {s}: no such scenario file", file=sys.stderr)
            return 2
    if not a.sim.is_file():
        print(f"check_identical: {a.sim}: no dwa3d-sim (build first)", file=sys.stderr)
        return 2
    work = a.out or pathlib.Path(tempfile.mkdtemp(prefix="check_identical."))
    work.mkdir(parents=True, exist_ok=True)
    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.j)) as pool:
            rows = list(pool.map(lambda s: compare(a.sim, s, work, a.set), scenarios))
    except RuntimeError as e:
        print(f"check_identical: {e}", file=sys.stderr)
        return 2
    finally:
        if a.out is None:
            shutil.rmtree(work, ignore_errors=True)
    print("| scenario | outcome | rows | trajectory.csv | paths.json | summary.json (simulated) "
          "| rtf fast | rtf reference |")
    print("|---|---|---|---|---|---|---|---|")
    ok = True
    for r in rows:
        same = [r["trajectory.csv"], r["paths.json"], r["summary.json"]]
        ok = ok and all(same)
        marks = " | ".join("identical" if x else "DIFFERS" for x in same)
        print(f"| {r['scenario']} | {r['outcome']} | {r['rows']} | {marks} | "
              f"{r['rtf_fast']:.1f} | {r['rtf_reference']:.1f} |")
    print(f"{sum(all([r['trajectory.csv'], r['paths.json'], r['summary.json']]) for r in rows)} "
          f"of {len(rows)} scenarios identical")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
