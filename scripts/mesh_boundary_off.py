#!/usr/bin/python3
"""The boundary triangles of a tet mesh as an OFF surface, so that a peer
(tetgen -pY) meshes exactly the surface a revised mesh kept:
    scripts/mesh_boundary_off.py MESH.mesh OUT.off
The Medit file's Triangles are the boundary facets (write_mesh.h)."""
import sys

import meshio

m = meshio.read(sys.argv[1])
tri = m.cells_dict["triangle"]
used = sorted(set(tri.flatten()))
index = {v: i for i, v in enumerate(used)}
with open(sys.argv[2], "w") as f:
    f.write("OFF\n%d %d 0\n" % (len(used), len(tri)))
    for v in used:
        f.write("%.17g %.17g %.17g\n" % tuple(m.points[v]))
    for t in tri:
        f.write("3 %d %d %d\n" % (index[t[0]], index[t[1]], index[t[2]]))
