"""rd_mesh and rd_segment on images of any topology (issue 17), checked from
the outside: the JSON report and the written mesh read back by meshio.

usage: image_cli_check.py RD_MESH RD_SEGMENT SKULL LIVER HOLLOW_OFF OUTDIR
"""
import json
import os
import subprocess
import sys

import meshio

rd_mesh, rd_segment, skull, liver, hollow, out = sys.argv[1:7]
os.makedirs(out, exist_ok=True)


def run(args, expect=0):
    p = subprocess.run(args, capture_output=True, text=True)
    assert p.returncode == expect, (args, p.returncode, p.stderr[-2000:])
    return p


def mesh_and_check(args, path, algorithm):
    if os.path.exists(path):
        os.remove(path)
    p = run([rd_mesh] + args + ["--algorithm", algorithm, "--report", "json", "--output", path])
    r = json.loads(p.stdout)["reports"][0]
    assert r["validity"]["valid"], r["validity"]
    assert r["validity"]["boundary_self_intersections"] == 0
    m = meshio.read(path)
    tets = sum(len(c.data) for c in m.cells if c.type == "tetra")
    assert tets == r["mesh"]["output_tets"], (tets, r["mesh"])
    return p, r


# The skull, as a new user types it (no --segmentation: auto takes the
# iso-surface since the bone is not genus 0, and says so).
p, r = mesh_and_check([skull, "--threshold", "2.9", "--granularity", "20"], os.path.join(out, "skull_revised.mesh"),
                      "revised")
assert "the marching iso-surface is used" in p.stderr, p.stderr[-2000:]
b = r["boundary"]
assert b["input_facets_preserved"] == b["input_facets"] and b["input_vertices_preserved"] == b["input_vertices"], b
assert r["slivers"]["min_dihedral_below_5"] == 0, r["slivers"]
mesh_and_check([skull, "--threshold", "2.9", "--granularity", "20"], os.path.join(out, "skull_space.mesh"), "space")
# Space-Disassembling straight from the image: no surface, no facets promised
p, r = mesh_and_check([skull, "--threshold", "2.9", "--granularity", "20", "--segmentation", "none"],
                      os.path.join(out, "skull_direct.vtu"), "space")
assert "no surface" in p.stderr, p.stderr[-2000:]

# The balloon, asked for by name, refuses the skull and names the way out.
p = run([rd_mesh, skull, "--threshold", "2.9", "--segmentation", "balloon", "--quiet"], expect=1)
assert "is not genus 0" in p.stderr and "--segmentation marching" in p.stderr, p.stderr
# --segmentation none is for Space-Disassembling only
p = run([rd_mesh, skull, "--threshold", "2.9", "--segmentation", "none", "--algorithm", "revised", "--quiet"], expect=1)
assert "needs --algorithm space" in p.stderr, p.stderr

# A hollow ball through all three meshers: every column valid, exit 0.
p = run([rd_mesh, hollow, "--algorithm", "all", "--granularity", "10", "--report", "json"])
assert all(x["validity"]["valid"] for x in json.loads(p.stdout)["reports"])
assert "inner shell faces into its cavity" in p.stderr, p.stderr

# Know the image: the liver's labels, the skull's threshold.
p = run([rd_segment, liver, "--list-labels", "--quiet"])
rows = [l for l in p.stdout.splitlines() if l.startswith("| label")]
assert [l.split("|")[1].split()[1] for l in rows] == ["84", "85", "127", "255"], p.stdout
p = run([rd_segment, liver, "--list-labels", "--label", "127", "--quiet"])
rows = [l for l in p.stdout.splitlines() if l.startswith("| label")]
assert [l.split("|")[1].split()[1] for l in rows] == ["127"], p.stdout
p = run([rd_segment, skull, "--list-labels", "--threshold", "2.9", "--quiet"])
assert "intensities from" in p.stdout, p.stdout
row = [l for l in p.stdout.splitlines() if l.startswith("| intensity >= 2.9")]
assert len(row) == 1, p.stdout
cols = [c.strip() for c in row[0].split("|")[1:-1]]
assert cols[1] == "22490" and cols[4] == "3", cols  # voxels, genus
print("image CLI checks passed")
