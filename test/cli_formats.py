"""rd_mesh writes each output format; meshio, an independent reader, must find
the counts the JSON report gives: points, tets and boundary triangles."""
import json
import os
import subprocess
import sys

import meshio

rd_mesh, surface, outdir = sys.argv[1:4]
failures = []
for ext in ("mesh", "vtu", "msh", "node"):
    out = os.path.join(outdir, "formats." + ext)
    run = subprocess.run([rd_mesh, surface, "--granularity", "10", "--output", out,
                          "--report", "json", "--quiet"], capture_output=True, text=True)
    if run.returncode != 0:
        failures.append(f"{ext}: rd_mesh failed: {run.stderr.strip()}")
        continue
    report = json.loads(run.stdout)["reports"][0]
    want_points = report["mesh"]["output_points"]
    want_tets = report["mesh"]["output_tets"]
    want_tris = report["validity"]["boundary_facets"]
    m = meshio.read(out)
    tets = sum(len(c.data) for c in m.cells if c.type == "tetra")
    tris = sum(len(c.data) for c in m.cells if c.type == "triangle")
    if ext == "node":
        # meshio reads .node/.ele only; count the .face file's triangles here.
        with open(os.path.join(outdir, "formats.face")) as f:
            header = next(l for l in f if l.strip() and not l.startswith("#"))
            tris = int(header.split()[0])
    got = (len(m.points), tets, tris)
    # VTU stores tets only; the others store the boundary triangles too.
    want = (want_points, want_tets, 0 if ext == "vtu" else want_tris)
    print(f"{ext}: meshio read points/tets/triangles {got}, report says {want}")
    if got != want:
        failures.append(f"{ext}: {got} != {want}")
if failures:
    print("\n".join(failures))
    sys.exit(1)
