#!/usr/bin/env python3
"""Upper bound on the min dihedral angle of any tet mesh that keeps a closed
triangle surface facet for facet (no Steiner point on the surface, as
TetGen -Y, and the revised mesher with --surface none).

The tets around a surface edge fill the solid's wedge at that edge, so each
of them has a dihedral angle at that edge no larger than the wedge's angle:
the interior angle between the edge's two facets. The mesh's min dihedral
angle is therefore at most the smallest interior angle over the surface's
edges. The script prints that bound and how many edges are under 5, 10 and
15 degrees. The facets must be consistently oriented (outward normals).

    scripts/dihedral_bound.py IN.off
"""
import math
import sys


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def interior_angle(p, q, a, b):
    """Interior angle at edge pq between the facets (p, q, a) and (q, p, b),
    outward oriented: pi for a flat edge, small for a sharp ridge."""
    e = sub(q, p)
    u = sub(a, p)
    v = sub(b, p)
    # Components of u and v perpendicular to the edge.
    ee = dot(e, e)
    u = sub(u, tuple(x * dot(u, e) / ee for x in e))
    v = sub(v, tuple(x * dot(v, e) / ee for x in e))
    angle = math.atan2(math.sqrt(dot(cross(u, v), cross(u, v))), dot(u, v))
    # Reflex when b lies outside facet (p, q, a), i.e. on the side its outward normal points to.
    n = cross(sub(q, p), sub(a, p))
    return 2 * math.pi - angle if dot(n, sub(b, p)) > 0 else angle


def main():
    words = open(sys.argv[1]).read().split()
    nv, nf = int(words[1]), int(words[2])
    pts = [tuple(map(float, words[4 + 3 * i:7 + 3 * i])) for i in range(nv)]
    i = 4 + 3 * nv
    half = {}
    for _ in range(nf):
        n = int(words[i])
        f = [int(v) for v in words[i + 1:i + 1 + n]]
        i += n + 1
        for k in range(3):
            half[(f[k], f[(k + 1) % 3])] = f[(k + 2) % 3]
    angles = []
    for (p, q), a in half.items():
        if p < q:
            b = half.get((q, p))
            if b is None:
                sys.exit("edge (%d, %d) has one facet: the surface is open or not oriented" % (p, q))
            angles.append((math.degrees(interior_angle(pts[p], pts[q], pts[a], pts[b])), p, q))
    angles.sort()
    print("%d edges; the min dihedral of a tet mesh keeping every facet is at most %.2f degrees (edge %d-%d)"
          % (len(angles), angles[0][0], angles[0][1], angles[0][2]))
    for cut in (5, 10, 15):
        print("  edges with an interior angle under %g degrees: %d" % (cut, sum(1 for a in angles if a[0] < cut)))


if __name__ == "__main__":
    main()
