#!/usr/bin/env python3
"""Counts the cap triangles of a triangle OFF file: those with an angle over
LIMIT degrees (default 150). Tets standing on a cap cannot be well shaped,
whatever the mesher does, when the surface is kept facet for facet.

    scripts/cap_triangles.py IN.off [LIMIT]
"""
import math
import sys


def main():
    words = open(sys.argv[1]).read().split()
    limit = float(sys.argv[2]) if len(sys.argv) > 2 else 150.0
    nv, nf = int(words[1]), int(words[2])
    pts = [tuple(map(float, words[4 + 3 * i:7 + 3 * i])) for i in range(nv)]
    i = 4 + 3 * nv
    caps, worst = 0, 0.0
    for _ in range(nf):
        n = int(words[i])
        tri = [pts[int(v)] for v in words[i + 1:i + 1 + n]]
        i += n + 1
        largest = 0.0
        for k in range(3):
            a, b, c = tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]
            u = [b[j] - a[j] for j in range(3)]
            v = [c[j] - a[j] for j in range(3)]
            cos = sum(u[j] * v[j] for j in range(3)) / math.sqrt(sum(x * x for x in u) * sum(x * x for x in v))
            largest = max(largest, math.degrees(math.acos(max(-1.0, min(1.0, cos)))))
        caps += largest > limit
        worst = max(worst, largest)
    print("%d of %d triangles have an angle over %g degrees; the largest angle is %.1f" % (caps, nf, limit, worst))


if __name__ == "__main__":
    main()
