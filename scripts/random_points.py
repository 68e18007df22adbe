#!/usr/bin/env python3
"""N points uniform in the unit cube (Python's random, seeded), one per line:
the input of the rd_delaunay timing in doc/benchmarks.md, section 4.

    scripts/random_points.py N OUT.xyz [--seed 2]
"""
import argparse
import random

ap = argparse.ArgumentParser()
ap.add_argument("n", type=int)
ap.add_argument("output")
ap.add_argument("--seed", type=int, default=2)
a = ap.parse_args()
random.seed(a.seed)
with open(a.output, "w") as f:
    for _ in range(a.n):
        f.write("%.17g %.17g %.17g\n" % (random.random(), random.random(), random.random()))
