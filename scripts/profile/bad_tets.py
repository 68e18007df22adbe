#!/usr/bin/python3
"""Where a tet mesh's tets under 5 degrees are (doc/corpus.md, the sliver bar re-measured).

    /usr/bin/python3 scripts/profile/bad_tets.py MESH

MESH is anything meshio reads (.mesh, .vtu, .msh). Prints the tet count, the tets whose
min dihedral angle is under 5 degrees, and of those: how many have four boundary vertices,
how many have at least one boundary face, how many have none. A boundary face is a
triangle of one tet only; boundary vertices are the vertices of boundary faces.
"""
import sys
from collections import Counter

import meshio
import numpy as np


def min_dihedral_deg(p):
    best = 180.0
    for i, j in [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]:
        k, l = [x for x in range(4) if x not in (i, j)]
        e = p[j] - p[i]
        e = e / np.linalg.norm(e)
        a = p[k] - p[i]
        a = a - a.dot(e) * e
        b = p[l] - p[i]
        b = b - b.dot(e) * e
        c = a.dot(b) / np.linalg.norm(a) / np.linalg.norm(b)
        best = min(best, np.degrees(np.arccos(np.clip(c, -1, 1))))
    return best


def faces_of(t):
    return [tuple(sorted(f)) for f in ((t[1], t[2], t[3]), (t[0], t[2], t[3]), (t[0], t[1], t[3]), (t[0], t[1], t[2]))]


def main():
    m = meshio.read(sys.argv[1])
    points, tets = m.points, m.cells_dict["tetra"]
    count = Counter(f for t in tets for f in faces_of(t))
    boundary = {v for f, c in count.items() if c == 1 for v in f}
    bad = four = with_face = without_face = 0
    for t in tets:
        if min_dihedral_deg(points[t]) >= 5:
            continue
        bad += 1
        four += all(v in boundary for v in t)
        if any(count[f] == 1 for f in faces_of(t)):
            with_face += 1
        else:
            without_face += 1
    print(f"tets {len(tets)}, under 5 degrees {bad}: with four boundary vertices {four}, "
          f"with a boundary face {with_face}, with none {without_face}")


if __name__ == "__main__":
    main()
