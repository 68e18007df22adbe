#!/usr/bin/env python3
"""Writes the tiny adversarial surfaces of test_surface_input (run once; the
outputs are committed). Each file isolates one input problem; see README.md."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def cube_points(lo=0.0, hi=1.0):
    # corner c at (c&1, (c>>1)&1, (c>>2)&1), as in internal/space_disassembling/cube_split.h
    return [tuple(lo + (hi - lo) * ((c >> k) & 1) for k in range(3)) for c in range(8)]


# outward quads of the unit cube (checked by the cross products in the tests)
CUBE_QUADS = [(0, 4, 6, 2), (1, 3, 7, 5), (0, 1, 5, 4),
              (2, 6, 7, 3), (0, 2, 3, 1), (4, 5, 7, 6)]


def cube_triangles(offset=0):
    tris = []
    for a, b, c, d in CUBE_QUADS:
        tris += [(a, b, c), (a, c, d)]
    return [tuple(i + offset for i in t) for t in tris]


def sub(p, q):
    return tuple(a - b for a, b in zip(p, q))


def det3(u, v, w):
    return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
            + u[2] * (v[0] * w[1] - v[1] * w[0]))


def tet_faces(pts, a, b, c, d):
    """Outward faces of tet (a,b,c,d) whatever the orientation of the 4 points."""
    if det3(sub(pts[b], pts[a]), sub(pts[c], pts[a]), sub(pts[d], pts[a])) < 0:
        b, c = c, b
    # (a,b,c,d) positive: the outward faces are these
    return [(b, c, d), (a, d, c), (a, b, d), (a, c, b)]


def fmt(x):
    return repr(float(x)) if not isinstance(x, str) else x


def write_off(name, pts, faces, raw_points=None):
    with open(os.path.join(HERE, name), "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(pts), len(faces)))
        for p in (raw_points or pts):
            f.write(" ".join(fmt(x) for x in p) + "\n")
        for fc in faces:
            f.write("%d %s\n" % (len(fc), " ".join(str(i) for i in fc)))


def write_obj(name, pts, faces):
    with open(os.path.join(HERE, name), "w") as f:
        f.write("# unit cube, quads, 1-based indices\n")
        for p in pts:
            f.write("v %s\n" % " ".join(fmt(x) for x in p))
        for fc in faces:
            f.write("f %s\n" % " ".join(str(i + 1) for i in fc))


def normal(p, q, r):
    u, v = sub(q, p), sub(r, p)
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def write_stl_ascii(name, pts, tris):
    with open(os.path.join(HERE, name), "w") as f:
        f.write("solid cube\n")
        for t in tris:
            p, q, r = (pts[i] for i in t)
            f.write("  facet normal %g %g %g\n    outer loop\n" % normal(p, q, r))
            for v in (p, q, r):
                f.write("      vertex %s\n" % " ".join(fmt(x) for x in v))
            f.write("    endloop\n  endfacet\n")
        f.write("endsolid cube\n")


def write_stl_binary(name, pts, tris):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(b"binary STL written by make_test_data.py".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            p, q, r = (pts[i] for i in t)
            f.write(struct.pack("<3f", *normal(p, q, r)))
            for v in (p, q, r):
                f.write(struct.pack("<3f", *v))
            f.write(struct.pack("<H", 0))


def write_ply(name, pts, faces, binary):
    header = ("ply\nformat %s 1.0\ncomment unit cube\nelement vertex %d\n"
              "property double x\nproperty double y\nproperty double z\n"
              "element face %d\nproperty list uchar int vertex_indices\nend_header\n"
              % ("binary_little_endian" if binary else "ascii", len(pts), len(faces)))
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(header.encode())
        for p in pts:
            f.write(struct.pack("<3d", *p) if binary else (" ".join(fmt(x) for x in p) + "\n").encode())
        for fc in faces:
            if binary:
                f.write(struct.pack("<B%di" % len(fc), len(fc), *fc))
            else:
                f.write(("%d %s\n" % (len(fc), " ".join(str(i) for i in fc))).encode())


def main():
    cube = cube_points()
    tris = cube_triangles()

    # valid inputs in every format
    write_off("cube.off", cube, tris)
    write_off("quad_cube.off", cube, CUBE_QUADS)
    write_obj("cube.obj", cube, CUBE_QUADS)
    write_stl_ascii("cube_ascii.stl", cube, tris)
    write_stl_binary("cube_binary.stl", cube, tris)
    write_ply("cube_ascii.ply", cube, tris, binary=False)
    write_ply("cube_binary.ply", cube, CUBE_QUADS, binary=True)
    with open(os.path.join(HERE, "cube.xyz"), "w") as f:  # valid OFF, unknown extension
        f.write(open(os.path.join(HERE, "cube.off")).read())

    # open cube: bottom (z=0) and top (z=1) squares missing -> 8 border edges, 2 holes
    write_off("open_cube.off", cube, tris[:8])

    # two tetrahedra glued along edge (0,1) only: the edge has 4 faces
    pts = [(0, 0, 0), (1, 0, 0), (0.5, 1, 0.2), (0.5, 0.6, 1), (0.5, -1, 0.2), (0.5, -0.6, -1)]
    write_off("nonmanifold_edge.off", pts, tet_faces(pts, 0, 1, 2, 3) + tet_faces(pts, 0, 1, 4, 5))

    # two tetrahedra touching at vertex 0 only
    pts = [(0, 0, 0), (1, 0.2, 0), (1, 1, 0.3), (1, 0.3, 1), (-1, -0.2, 0), (-1, -1, -0.3), (-1, -0.3, -1)]
    write_off("nonmanifold_vertex.off", pts, tet_faces(pts, 0, 1, 2, 3) + tet_faces(pts, 0, 4, 5, 6))

    # two separate tetrahedra that pass through each other
    pts = [(0, 0, 0), (2, 0, 0), (0, 2, 0), (0, 0, 2),
           (0.5, 0.5, 0.5), (-1, 0.4, 0.3), (0.4, -1, 0.3), (0.3, 0.4, -1)]
    write_off("intersecting_tets.off", pts, tet_faces(pts, 0, 1, 2, 3) + tet_faces(pts, 4, 5, 6, 7))

    # one connected surface through itself: cube corner 7 pushed out beyond the x=0 face
    pts = list(cube)
    pts[7] = (-0.5, 0.5, 0.5)
    write_off("self_intersecting.off", pts, tris)

    # a small cube inside a big one, both outward, not touching
    big, small = cube_points(0.0, 3.0), cube_points(1.0, 2.0)
    write_off("nested_cubes.off", big + small, cube_triangles() + cube_triangles(8))

    # two disjoint cubes, the second one inward: a valid input, one component flipped
    far = cube_points(2.0, 3.0)
    write_off("two_cubes_one_inward.off", cube + far,
              cube_triangles() + [(a, c, b) for a, b, c in cube_triangles(8)])

    # one face of a cube oriented against its neighbours
    bad = list(tris)
    bad[5] = (bad[5][0], bad[5][2], bad[5][1])
    write_off("inconsistent_orientation.off", cube, bad)

    # tetrahedron with a midpoint M=4 on edge (0,1): face (0,1,3) is split into
    # (0,4,3),(4,1,3), face (0,2,1) keeps the edge, and the zero-area face (0,1,4)
    # closes the T-junction. The result is closed and manifold; only the cap is bad.
    pts = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (0.5, 0, 0)]
    f = tet_faces(pts, 0, 1, 2, 3)  # [(1,2,3),(0,3,2),(0,1,3),(0,2,1)]
    assert f[2] == (0, 1, 3) and f[3] == (0, 2, 1)
    write_off("degenerate_face.off", pts, [f[0], f[1], (0, 4, 3), (4, 1, 3), f[3], (0, 1, 4)])

    # tetrahedron with a NaN coordinate
    pts = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    raw = [(0, 0, 0), (1, 0, 0), ("nan", 1, 0), (0, 0, 1)]
    write_off("nan_coordinate.off", pts, tet_faces(pts, 0, 1, 2, 3), raw_points=raw)
    nanpts = [(0, 0, 0), (1, 0, 0), (float("nan"), 1, 0), (0, 0, 1)]
    write_stl_binary("nan_coordinate.stl", nanpts, tet_faces(pts, 0, 1, 2, 3))
    with open(os.path.join(HERE, "inf_coordinate.obj"), "w") as f:
        f.write("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 -inf\n")
        for t in tet_faces(pts, 0, 1, 2, 3):
            f.write("f %d %d %d\n" % tuple(i + 1 for i in t))

    # inward tetrahedron
    write_off("inward_tet.off", pts, [(a, c, b) for a, b, c in tet_faces(pts, 0, 1, 2, 3)])

    # a face refers to a vertex that does not exist
    write_off("bad_index.off", pts, tet_faces(pts, 0, 1, 2, 3)[:3] + [(0, 1, 9)])

    # a crack: the x=0 square uses a copy (vertex 8) of corner 0
    write_off("cube_duplicate_vertex.off", cube + [cube[0]],
              [tuple(8 if (i == 0 and k < 2) else i for i in t) for k, t in enumerate(tris)])

    # an extra face naming a vertex twice
    write_off("repeated_vertex_face.off", cube, tris + [(0, 0, 1)])

    # a vertex that no face uses
    write_off("cube_isolated_vertex.off", cube + [(5.0, 5.0, 5.0)], tris)

    # binary STL announcing 12 facets but holding 5
    write_stl_binary("truncated.stl", cube, tris)
    path = os.path.join(HERE, "truncated.stl")
    data = open(path, "rb").read()
    open(path, "wb").write(data[:84 + 5 * 50])

    # empty file, a file with no faces, garbage text
    open(os.path.join(HERE, "empty.off"), "w").close()
    write_off("no_faces.off", [], [])
    garbage = "This is not a mesh.\nIt is 42 lines of prose... or not.\n"
    for name in ("garbage.off", "garbage.obj", "garbage.stl", "garbage.ply"):
        with open(os.path.join(HERE, name), "w") as f:
            f.write(garbage)


if __name__ == "__main__":
    main()
