#!/usr/bin/env python3
"""Writes a rotated, scaled and shifted copy of a triangle OFF file.

Used for the revised mesher's robustness sweep (doc/revised_delaunay.md):
the lattice of preset points is axis-aligned, so a rotated organ meets it
differently. The rotation comes from the seed only (Python's random module is
reproducible for a given seed).

    scripts/rotate_off.py IN.off OUT.off [SEED]
"""
import math
import random
import sys


def main():
    src, dst = sys.argv[1], sys.argv[2]
    seed = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    words = open(src).read().split()
    if words[0] != "OFF":
        sys.exit("rotate_off.py: %s is not an OFF file" % src)
    nv, nf = int(words[1]), int(words[2])
    rng = random.Random(seed)
    a, b = rng.uniform(0, 2 * math.pi), rng.uniform(0, 2 * math.pi)
    rz = [[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]]
    rx = [[1, 0, 0], [0, math.cos(b), -math.sin(b)], [0, math.sin(b), math.cos(b)]]
    r = [[sum(rz[i][k] * rx[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    out = ["OFF", "%d %d 0" % (nv, nf)]
    i = 4
    for _ in range(nv):
        p = [float(x) for x in words[i:i + 3]]
        i += 3
        out.append("%.17g %.17g %.17g" % tuple(7.3 * sum(r[k][j] * p[j] for j in range(3)) + 1.1 for k in range(3)))
    for _ in range(nf):
        n = int(words[i])
        out.append(" ".join(words[i:i + n + 1]))
        i += n + 1
    with open(dst, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
