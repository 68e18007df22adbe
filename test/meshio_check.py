#!/usr/bin/python3
"""Reads a mesh file with meshio (an independent reader) and checks it.

usage: meshio_check.py FILE NPOINTS NTETS NTRIANGLES

Checks the number of points, of tetrahedra and of triangles; that every
tetrahedron has positive volume (so the index base and the vertex order
survived); and, when triangles are present, that they are exactly the
boundary faces of the tets, each oriented outward (its tet's fourth vertex
behind it). meshio's TetGen reader reads
.node/.ele only, so for .node the .face file is parsed here (the format is
"<#faces> <#markers>" then "<index> <a> <b> <c> [marker]", base of .node).
Exits 0 on success, 1 with a message otherwise.
"""
import pathlib
import sys

import meshio
import numpy as np


def fail(msg):
    print(f"meshio_check: {sys.argv[1]}: {msg}", file=sys.stderr)
    sys.exit(1)


def read_tetgen_faces(node_path):
    node_path = pathlib.Path(node_path)
    with open(node_path) as f:
        lines = [l.split() for l in f if l.strip() and not l.lstrip().startswith("#")]
    base = int(lines[1][0]) if len(lines) > 1 else 0
    face_path = node_path.with_suffix(".face")
    with open(face_path) as f:
        lines = [l.split() for l in f if l.strip() and not l.lstrip().startswith("#")]
    count = int(lines[0][0])
    rows = lines[1:]
    if len(rows) != count:
        fail(f"{face_path} announces {count} faces but has {len(rows)}")
    return np.array([[int(x) for x in r[1:4]] for r in rows], dtype=int).reshape(-1, 3) - base


def main():
    if len(sys.argv) != 5:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    path = sys.argv[1]
    want_points, want_tets, want_tris = (int(a) for a in sys.argv[2:5])
    # Name the reader: meshio would otherwise try ANSYS first for .msh.
    readers = {".mesh": "medit", ".vtu": "vtu", ".msh": "gmsh", ".node": "tetgen"}
    reader = readers.get(pathlib.Path(path).suffix)
    if reader is None:
        fail(f"no reader for this extension (expected one of {', '.join(readers)})")
    try:
        mesh = meshio.read(path, file_format=reader)
    except Exception as e:  # any reader failure is a failed check
        fail(f"meshio cannot read it: {e!r}")

    points = np.asarray(mesh.points, dtype=float)
    tets = [np.asarray(b.data) for b in mesh.cells if b.type == "tetra"]
    tets = np.concatenate(tets) if tets else np.zeros((0, 4), dtype=int)
    if path.endswith(".node"):
        tris = read_tetgen_faces(path)
    else:
        tris = [np.asarray(b.data) for b in mesh.cells if b.type == "triangle"]
        tris = np.concatenate(tris) if tris else np.zeros((0, 3), dtype=int)

    if len(points) != want_points:
        fail(f"{len(points)} points, expected {want_points}")
    if len(tets) != want_tets:
        fail(f"{len(tets)} tetrahedra, expected {want_tets}")
    if len(tris) != want_tris:
        fail(f"{len(tris)} triangles, expected {want_tris}")
    for name, cells in (("tetrahedron", tets), ("triangle", tris)):
        if len(cells) and (cells.min() < 0 or cells.max() >= len(points)):
            fail(f"{name} indices out of range [0, {len(points)})")

    total = 0.0
    if len(tets):
        p = points[tets]
        vol = np.einsum("ij,ij->i", p[:, 1] - p[:, 0],
                        np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 0])) / 6.0
        if not np.all(vol > 0):
            fail(f"{int(np.sum(vol <= 0))} tetrahedra without positive volume")
        total = float(vol.sum())
    if len(tris) and len(tets):
        # The triangles must be exactly the tets' boundary faces (faces of one
        # tet only), each oriented with its tet's fourth vertex behind it.
        faces = {}
        for t in tets:
            for i in range(4):
                key = tuple(sorted(int(t[j]) for j in range(4) if j != i))
                faces[key] = None if key in faces else int(t[i])
        boundary = {k: apex for k, apex in faces.items() if apex is not None}
        if len(boundary) != len(tris):
            fail(f"{len(tris)} triangles but the tets have {len(boundary)} boundary faces")
        for tri in tris:
            key = tuple(sorted(int(v) for v in tri))
            if key not in boundary:
                fail(f"triangle {list(tri)} is not a boundary face of the tets")
            p0, p1, p2 = points[tri]
            behind = np.dot(np.cross(p1 - p0, p2 - p0), points[boundary[key]] - p0)
            if not behind < 0:
                fail(f"triangle {list(tri)} is not oriented outward")

    if path.endswith(".msh"):
        for group in ("boundary", "domain"):
            if group not in mesh.field_data:
                fail(f"physical group '{group}' missing")

    print(f"meshio_check: {path}: {len(points)} points, {len(tets)} tets, "
          f"{len(tris)} triangles, volume {total:.12g}: OK")


if __name__ == "__main__":
    main()
