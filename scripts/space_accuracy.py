#!/usr/bin/python3
"""Measures Space-Disassembling's boundary accuracy with rd_mesh's JSON report.

usage: scripts/space_accuracy.py [GRANULARITY ...]   (after scripts/build)
Prints a markdown table: tets, min dihedral, volume error and the Hausdorff
distance in cube edges (h = longest bbox side / g), per input and granularity.
"""
import json
import os
import subprocess
import sys

import meshio  # Debian's python3-meshio, an independent reader of the inputs

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
rd_mesh = os.path.join(root, "build", "bin", "rd_mesh")
inputs = ["sphere", "ellipsoid", "blobby", "femur", "elephant"]
grans = [int(g) for g in sys.argv[1:]] or [5, 10, 20, 40]

print("| input | g | tets | valid | min dihedral [deg] | volume error [%] | Hausdorff / h |")
print("|---|---|---|---|---|---|---|")
for name in inputs:
    path = os.path.join(root, "build", "data", "meshes", name + ".off")
    pts = meshio.read(path).points
    longest = max(pts[:, a].max() - pts[:, a].min() for a in range(3))
    for g in grans:
        run = subprocess.run([rd_mesh, path, "--granularity", str(g), "--report", "json", "--quiet"],
                             capture_output=True, text=True, check=True)
        r = json.loads(run.stdout)["reports"][0]
        h = longest / g
        print(f"| {name} | {g} | {r['mesh']['output_tets']} | {r['validity']['valid']} | "
              f"{r['dihedral']['min_deg']:.2f} | {100 * r['volume']['volume_error']:.3f} | "
              f"{r['boundary']['hausdorff_distance'] / h:.3f} |")
