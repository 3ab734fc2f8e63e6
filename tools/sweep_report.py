#!/usr/bin/env python3
"""Heatmaps and a worst-runs ranking for a `dwa3d-sim sweep` (or `merge`) folder.

    python3 tools/sweep_report.py SWEEP_DIR --x dwa.k_psi --y dwa.r_search_m [--out DIR]

Reads SWEEP_DIR/results.csv and writes into DIR (default SWEEP_DIR/report):
  success_rate.png      pass / runs over the two swept keys, one panel per scenario
  time_to_goal_s.png    median time to goal (successful runs)
  min_clearance_m.png   median minimum true clearance
  avoidance.<obst>.png  the side most often flown around each judged obstacle, with its share
  worst_runs.md         the worst runs (crash, timeout, error, fail; then least clearance), each
                        linked to its run folder (relative links)
Swept keys other than --x, --y and the panel key are pooled (named in the titles). Needs
python3-matplotlib (Debian). Exit 2 for bad arguments.
"""
import argparse
import csv
import math
import os
import statistics
import sys

STATUS_RANK = {"crash": 0, "timeout": 1, "error": 2, "missing": 3, "fail": 4, "pass": 5}
SIDE_COLOURS = {"beside": "#4c72b0", "over": "#dd8452", "under": "#55a868",
                "through": "#8172b3", "none": "#bbbbbb", "": "#ffffff"}


def fail(message):
    print("sweep_report.py: " + message, file=sys.stderr)
    sys.exit(2)


def number(text):
    try:
        v = float(text)
    except ValueError:
        return math.nan
    return v


def rounded(text, digits):
    v = number(text)
    return "" if math.isnan(v) else "{:.{}f}".format(v, digits)


def ordered(values):
    """Distinct values, numerically when they all are numbers, else in order of appearance."""
    distinct = list(dict.fromkeys(values))
    if all(not math.isnan(number(v)) for v in distinct):
        return sorted(distinct, key=number)
    return distinct


def median(values):
    finite = [v for v in values if not math.isnan(v)]
    return statistics.median(finite) if finite else math.nan


def swept_keys(header):
    """Columns between seed and status: the swept keys, in grid order."""
    return header[header.index("seed") + 1:header.index("status")]


def draw(plt, cells, xs, ys, facets, args, title, name, out_dir, numeric=True, vmin=None,
         vmax=None, cmap="viridis", fmt="{:.2f}"):
    fig, axes = plt.subplots(1, len(facets), figsize=(1.1 + 0.9 * len(xs) * len(facets) + 1.2,
                                                      1.6 + 0.55 * len(ys)),
                             squeeze=False, constrained_layout=True)
    image = None
    for ax, facet in zip(axes[0], facets):
        if numeric:
            grid = [[cells.get((facet, x, y), math.nan) for x in xs] for y in ys]
            masked = [[(v if not math.isnan(v) else float("nan")) for v in row] for row in grid]
            image = ax.imshow(masked, origin="lower", aspect="auto", cmap=cmap, vmin=vmin,
                              vmax=vmax)
            for j, row in enumerate(grid):
                for i, v in enumerate(row):
                    ax.text(i, j, "-" if math.isnan(v) else fmt.format(v), ha="center",
                            va="center", fontsize=8, color="black",
                            bbox=dict(boxstyle="round,pad=0.1", fc="white", alpha=0.6, lw=0))
        else:
            for j, y in enumerate(ys):
                for i, x in enumerate(xs):
                    side, share = cells.get((facet, x, y), ("", math.nan))
                    ax.add_patch(plt.Rectangle((i - 0.5, j - 0.5), 1, 1,
                                               color=SIDE_COLOURS.get(side, "#000000")))
                    label = side if math.isnan(share) else "{}\n{:.0%}".format(side, share)
                    ax.text(i, j, label, ha="center", va="center", fontsize=7)
            ax.set_xlim(-0.5, len(xs) - 0.5)
            ax.set_ylim(-0.5, len(ys) - 0.5)
        ax.set_xticks(range(len(xs)))
        ax.set_xticklabels(xs)
        ax.set_yticks(range(len(ys)))
        ax.set_yticklabels(ys)
        ax.set_xlabel(args.x)
        ax.set_ylabel(args.y)
        # A scenario panel is named by its file's stem.
        label = os.path.splitext(os.path.basename(facet))[0] if args.facet == "scenario" else facet
        ax.set_title(label, fontsize=9)
    if numeric and image is not None:
        fig.colorbar(image, ax=axes[0].tolist(), shrink=0.9)
    fig.suptitle(title, fontsize=10)
    path = os.path.join(out_dir, name)
    fig.savefig(path + ".tmp.png", dpi=110)
    os.replace(path + ".tmp.png", path)
    plt.close(fig)
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("sweep_dir")
    parser.add_argument("--x", required=True, help="swept key on the x axis")
    parser.add_argument("--y", required=True, help="swept key on the y axis")
    parser.add_argument("--facet", default="scenario", help="one panel per value (default scenario)")
    parser.add_argument("--out", help="output folder (default SWEEP_DIR/report)")
    parser.add_argument("--worst", type=int, default=20, help="runs in the ranking")
    try:
        args = parser.parse_args()
    except SystemExit as e:
        sys.exit(0 if e.code == 0 else 2)

    table = os.path.join(args.sweep_dir, "results.csv")
    try:
        with open(table, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        fail("{}: {}".format(table, e.strerror))
    if not rows:
        fail(table + ": empty")
    header, rows = rows[0], [dict(zip(rows[0], r)) for r in rows[1:]]
    keys = swept_keys(header)
    for k in (args.x, args.y):
        if k not in keys:
            fail("{}: not a swept key of this sweep (swept: {})".format(k, ", ".join(keys) or "none"))
    if args.facet not in header:
        fail(args.facet + ": no such column")
    pooled = [k for k in keys if k not in (args.x, args.y, args.facet)]
    # A key zipped with x or y takes one value per x (or y) value: not pooled.
    pooled = [k for k in pooled
              if len({(r[args.x], r[args.y], r[args.facet], r[k]) for r in rows}) >
              len({(r[args.x], r[args.y], r[args.facet]) for r in rows})]

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = args.out or os.path.join(args.sweep_dir, "report")
    os.makedirs(out_dir, exist_ok=True)
    xs = ordered([r[args.x] for r in rows])
    ys = ordered([r[args.y] for r in rows])
    facets = ordered([r[args.facet] for r in rows])
    groups = {}
    for r in rows:
        groups.setdefault((r[args.facet], r[args.x], r[args.y]), []).append(r)
    suffix = " (pooled over {})".format(", ".join(pooled)) if pooled else ""

    success = {k: sum(r["status"] == "pass" for r in g) / len(g) for k, g in groups.items()}
    written = [draw(plt, success, xs, ys, facets, args, "success rate" + suffix,
                    "success_rate.png", out_dir, vmin=0, vmax=1, cmap="RdYlGn")]
    for metric, title, cmap in (("time_to_goal_s", "median time to goal [s]", "viridis"),
                                ("min_clearance_m", "median minimum clearance [m]", "magma")):
        cells = {k: median([number(r[metric]) for r in g]) for k, g in groups.items()}
        written.append(draw(plt, cells, xs, ys, facets, args, title + suffix, metric + ".png",
                            out_dir, cmap=cmap))
    for column in [h for h in header if h.startswith("avoidance.")]:
        cells = {}
        for k, g in groups.items():
            sides = [r[column] for r in g if r[column]]
            if sides:
                best = sorted(set(sides), key=lambda s: (-sides.count(s), s))[0]
                cells[k] = (best, sides.count(best) / len(sides))
        written.append(draw(plt, cells, xs, ys, facets, args,
                            column[len("avoidance."):] + ": side flown" + suffix,
                            column + ".png", out_dir, numeric=False))

    def badness(r):
        clearance = number(r["min_clearance_m"])
        return (STATUS_RANK.get(r["status"], 3), math.inf if math.isnan(clearance) else clearance,
                int(r["index"]))

    worst = sorted(rows, key=badness)[:args.worst]
    lines = ["# Worst runs of {}".format(os.path.abspath(args.sweep_dir)), "",
             "Crash, timeout, error, then failures, then passes; ties by least clearance.", "",
             "| # | run | " + " | ".join(["scenario"] + keys + ["seed", "status", "outcome",
                                                               "min clearance [m]",
                                                               "time to goal [s]", "reason"]) + " |",
             "|" + " --- |" * (len(keys) + 9)]
    for i, r in enumerate(worst, 1):
        link = os.path.relpath(os.path.join(args.sweep_dir, r["folder"]), out_dir) + "/"
        cells = [str(i), "[{}]({})".format(r["id"], link), r["scenario"]] + [r[k] for k in keys]
        cells += [r["seed"], r["status"], r["outcome"], rounded(r["min_clearance_m"], 3),
                  rounded(r["time_to_goal_s"], 1), r["reason"].replace("|", "/")]
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "Heatmaps: " + ", ".join(
        "[{0}]({0})".format(os.path.basename(p)) for p in written), ""]
    ranking = os.path.join(out_dir, "worst_runs.md")
    with open(ranking + ".tmp", "w") as f:
        f.write("\n".join(lines))
    os.replace(ranking + ".tmp", ranking)
    for p in written + [ranking]:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
