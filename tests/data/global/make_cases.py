#!/usr/bin/env python3
"""Writes the global-planning cases used by the tests and benchmarks (run from this folder)."""
import json
import math

RES = 0.1


def box(lo, hi):
    """Voxel centres of the cells inside [lo, hi)."""
    pts = []
    n = [int(round((hi[i] - lo[i]) / RES)) for i in range(3)]
    for i in range(n[0]):
        for j in range(n[1]):
            for k in range(n[2]):
                pts.append([round(lo[0] + RES * (i + 0.5), 3), round(lo[1] + RES * (j + 0.5), 3),
                            round(lo[2] + RES * (k + 0.5), 3)])
    return pts


def case(occupied, start, goal, variant="rrt_star_size_aware", **planner):
    p = {"variant": variant, "seed": 7, "max_iterations": 3000, "time_limit_s": 10.0,
         "safety_distance_m": 0.3, "bounds": {"min": [-3, -3, 0], "max": [3, 3, 3]}}
    p.update(planner)
    return {"start": start, "goal": goal, "planner": p,
            "map": {"resolution": RES, "occupied": occupied}}


def dump(name, c):
    with open(name, "w") as f:
        json.dump(c, f, separators=(",", ":"))
        f.write("\n")


# The paper's wall: 1 m high, 1.5 m long, 0.3 m thick, between start and goal.
wall = box([-0.2, -0.8, 0.0], [0.1, 0.7, 1.0])
dump("wall.json", case(wall, [-2.0, 0.0, 0.7], [2.0, 0.0, 0.7]))

# A floor-to-ceiling wall across the arena with a 0.4 m wide slot (narrower than 2 x 0.3 m) at
# y = 0 and a 1.6 m opening at y in [1.8, 3.0)... the safe way round.
slot = box([-0.1, -3.0, 0.0], [0.1, -0.2, 3.0]) + box([-0.1, 0.2, 0.0], [0.1, 1.8, 3.0])
dump("narrow_gap.json", case(slot, [-2.0, 0.0, 1.5], [2.0, 0.0, 1.5]))

# Narrow gaps as in the paper's scene: pillars with 1.25-1.35 m gaps.
pillars = []
for (x, y) in [(-1.0, -1.3), (-1.0, 0.0), (-1.0, 1.3), (0.5, -0.65), (0.5, 0.65), (1.8, 0.0)]:
    pillars += box([x - 0.05, y - 0.05, 0.0], [x + 0.15, y + 0.15, 3.0])
dump("narrow_gaps.json", case(pillars, [-2.5, 0.0, 1.0], [2.5, 0.2, 1.0], safety_distance_m=0.4))

# Rings: a wall across the arena with one round opening of radius 0.5 m centred at z = 1.5, the
# goal beyond it; the only way through is the ring (the wall reaches floor, ceiling and sides).
ring = []
for p in box([-0.1, -3.0, 0.0], [0.1, 3.0, 3.0]):
    if math.hypot(p[1], p[2] - 1.5) > 0.5:
        ring.append(p)
dump("ring.json", case(ring, [-2.0, 0.0, 1.5], [2.0, 0.0, 1.5], safety_distance_m=0.2))

