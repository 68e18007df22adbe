"""rd_simulate against meshio and the library's own mesher:
simulate_cli_check.py RD_MESH RD_SIMULATE SURFACE OUTDIR

1. rd_mesh meshes SURFACE (revised, g = 8) to .mesh; rd_simulate's JSON
   report on it: success, the element bound below the global step, the
   smallest element step below the bound the boundary forces, CG converged,
   no tet inverted by the push (the revised mesh is fit for mass-spring);
   --output writes a VTU that meshio reads with the per-tet field.
2. meshio rewrites the mesh in its own encodings (binary zlib VTU, binary
   raw VTU, ASCII Gmsh 4.1 and 2.2, Medit); rd_simulate reads each and gives
   the same figures as on the original (the readers agree with meshio).
"""
import json
import math
import os
import subprocess
import sys

import meshio


def fail(why):
    print("FAIL: " + why)
    sys.exit(1)


def simulate(exe, path, *extra):
    p = subprocess.run([exe, path, "--report", "json", "--quiet", *extra], capture_output=True, text=True)
    if p.returncode != 0:
        fail("rd_simulate %s exited %d: %s" % (path, p.returncode, p.stderr))
    return json.loads(p.stdout)


def main():
    rd_mesh, rd_simulate, surface, out = sys.argv[1:5]
    os.makedirs(out, exist_ok=True)
    mesh = os.path.join(out, "revised.mesh")
    subprocess.run([rd_mesh, surface, "--algorithm", "revised", "--granularity", "8", "--quiet", "--report",
                    "none", "--output", mesh], check=True)
    field = os.path.join(out, "revised_steps.vtu")
    r = simulate(rd_simulate, mesh, "--pushes", "300", "--output", field)
    if r["status"] != "success":
        fail("status " + r["status"])
    if not r["min_element_time_step"] <= r["critical_time_step"] * (1 + 1e-12):
        fail("element bound %g above the global step %g" % (r["min_element_time_step"], r["critical_time_step"]))
    if not r["min_element_time_step"] <= r["surface_time_step_bound"]:
        fail("smallest element step above the bound the boundary forces")
    if not r["cg_converged"] or r["cg_relative_residual"] > 1e-8:
        fail("CG: %s" % r)
    if r["inverted_tets"]:
        fail("the push inverted tets %s of the revised mesh" % r["inverted_tets"])
    if r["pushes"] == 0 or r["pushes_not_at_rest"] != 0:
        fail("pushes %d, not at rest %d" % (r["pushes"], r["pushes_not_at_rest"]))
    m = meshio.read(field)
    steps = m.cell_data_dict["critical_time_step"]["tetra"]
    if len(steps) != r["tets"] or not math.isclose(min(steps), r["min_element_time_step"], rel_tol=1e-12):
        fail("the VTU field does not hold the element steps")

    keys = ["vertices", "tets", "critical_time_step", "min_element_time_step", "min_element", "cg_iterations",
            "clamped_vertices", "inverted_tets"]
    original = meshio.read(mesh)
    copies = [("zlib.vtu", dict(file_format="vtu", binary=True, compression="zlib")),
              ("raw.vtu", dict(file_format="vtu", binary=True, compression=None)),
              ("ascii.vtu", dict(file_format="vtu", binary=False)),
              ("v41.msh", dict(file_format="gmsh", binary=False)),
              ("v22.msh", dict(file_format="gmsh22", binary=False)),
              ("copy.mesh", dict(file_format="medit"))]
    base = simulate(rd_simulate, mesh, "--pushes", "50", "--no-condition")
    for name, kwargs in copies:
        path = os.path.join(out, "meshio_" + name)
        only_tets = meshio.Mesh(original.points, [("tetra", original.cells_dict["tetra"])])
        meshio.write(path, only_tets, **kwargs)
        got = simulate(rd_simulate, path, "--pushes", "50", "--no-condition")
        for k in keys:
            a, b = base[k], got[k]
            same = math.isclose(a, b, rel_tol=1e-9) if isinstance(a, float) else a == b
            if not same:
                fail("%s: %s is %s, the original gives %s" % (name, k, b, a))
    print("rd_simulate: revised mesh fit (0 inverted of %d pushes, step %.3g s); %d meshio encodings agree"
          % (r["pushes"], r["critical_time_step"], len(copies)))


main()
