#!/usr/bin/env python3
"""Points of an n x n x n integer grid, each moved by a uniform offset of at
most `jitter` per axis, written row by row (x fastest): the paper's scan
order, for `rd_delaunay --order input` (doc/robustness.md, "Walk against
grid").

    scripts/scan_points.py N OUT.xyz [--jitter 0.01] [--seed 1]
"""
import argparse
import random

ap = argparse.ArgumentParser()
ap.add_argument("n", type=int)
ap.add_argument("output")
ap.add_argument("--jitter", type=float, default=0.01)
ap.add_argument("--seed", type=int, default=1)
a = ap.parse_args()
rng = random.Random(a.seed)
with open(a.output, "w") as f:
    for k in range(a.n):
        for j in range(a.n):
            for i in range(a.n):
                f.write("%.17g %.17g %.17g\n" % (i + rng.uniform(-a.jitter, a.jitter),
                                                 j + rng.uniform(-a.jitter, a.jitter),
                                                 k + rng.uniform(-a.jitter, a.jitter)))
