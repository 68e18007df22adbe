#!/usr/bin/python3
"""Sliver bar measurement for one corpus input at granularity g (default 20).

    scripts/sliver_bar.py IN OUTDIR [--g 20] [--peer-timeout 120] [--rd-timeout 900]

Writes OUTDIR/result.json. doc/corpus.md ("The sliver bar") has the corpus
loop and the results; build first (scripts/build).

Steps (all external programs under `nice -n 10`):
 1. revised: build/bin/rd_mesh IN --algorithm revised --granularity g --quiet --report json
             --output OUTDIR/revised.mesh --save-surface OUTDIR/surface.off
    A run that did not keep the surface exits 1 and writes no mesh: it is recorded FAILED
    (its JSON report still gives the counts). The surface written by
    --save-surface is the one read_surface gave the mesher (merged, oriented, triangulated),
    17 digits: the same surface rd_compare hands to TetGen and Gmsh.
 2. TetGen -pY, as examples/baselines.h run_tetgen(): surface written as input.off
    ("OFF", "nv nf 0", %.17g coordinates, "3 a b c"), `tetgen -pY input.off` in a temp dir,
    reads input.1.node / input.1.ele.
 3. Gmsh, as run_gmsh(): surface.msh (format 2.2, %.17g), model.geo
    (Merge "surface.msh"; Surface Loop(1) = {1}; Volume(1) = {1}; Physical Volume(1) = {1};),
    `gmsh -3 model.geo -o volume.msh -format msh2 -clmax h -nt 1`, h = longest bbox side / g
    printed with 12 significant digits; tets = elements of type 4.
 4. Counting as compute_quality_3: a tet is "under 5 degrees" when its min dihedral angle
    (atan2(|nk x nl|, -nk.nl) over the 6 face pairs) is < 5 degrees; cells with a repeated
    vertex are skipped (bad cells). Flat cells are counted (their angle is 0 or 180).
 5. Forced: a tet under 5 degrees is forced when it has a dihedral angle < 5 degrees at an edge
    whose two endpoints are input vertices (mesh vertex matched to an input vertex: exact
    coordinates for the revised mesh, within 1e-10 * bbox diagonal per coordinate for the peers,
    as rd_compare's snap), the edge is a surface edge, and the surface's interior (wedge) angle
    at that edge, computed with scripts/dihedral_bound.py's interior_angle(), is < 5 degrees.
"""
import argparse
import importlib.util
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
BIN = os.path.join(HERE, "..", "build", "bin")
BOUND_SCRIPT = os.path.join(HERE, "dihedral_bound.py")
NICE = ["nice", "-n", "10"]
DEG = 180.0 / 3.14159265358979323846

spec = importlib.util.spec_from_file_location("dihedral_bound", BOUND_SCRIPT)
dihedral_bound = importlib.util.module_from_spec(spec)
spec.loader.exec_module(dihedral_bound)


# ---------------------------------------------------------------- surface ----
def read_off(path):
    words = open(path).read().split()
    assert words[0].endswith("OFF"), path
    nv, nf = int(words[1]), int(words[2])
    pts = [tuple(map(float, words[4 + 3 * i:7 + 3 * i])) for i in range(nv)]
    i = 4 + 3 * nv
    faces = []
    for _ in range(nf):
        n = int(words[i])
        assert n == 3, "non-triangle face in " + path
        faces.append(tuple(int(v) for v in words[i + 1:i + 4]))
        i += n + 1
    return pts, faces


def wedge_angles(pts, faces):
    """{(p, q) with p < q: interior angle in degrees}, as dihedral_bound.py computes it."""
    half = {}
    for f in faces:
        for k in range(3):
            half[(f[k], f[(k + 1) % 3])] = f[(k + 2) % 3]
    out = {}
    for (p, q), a in half.items():
        if p < q:
            b = half[(q, p)]
            out[(p, q)] = math.degrees(dihedral_bound.interior_angle(pts[p], pts[q], pts[a], pts[b]))
    return out


# ------------------------------------------------------------------ angles ---
FACE = np.array([[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]])
PAIRS = [(k, l) for k in range(4) for l in range(k + 1, 4)]  # faces k, l meet at edge {0..3} - {k, l}


def dihedrals(P, T):
    """(n, 6) dihedral angles in degrees; column c is the edge opposite PAIRS[c]'s complement."""
    p = P[T]  # n x 4 x 3
    n = []
    for k in range(4):
        a, b, c = p[:, FACE[k, 0]], p[:, FACE[k, 1]], p[:, FACE[k, 2]]
        n.append(np.cross(b - a, c - a))
    out = np.empty((len(T), 6))
    for c, (k, l) in enumerate(PAIRS):
        cr = np.linalg.norm(np.cross(n[k], n[l]), axis=1)
        out[:, c] = np.arctan2(cr, -np.einsum("ij,ij->i", n[k], n[l])) * DEG
    return out


def edge_of_pair(k, l):
    i, j = [v for v in range(4) if v not in (k, l)]
    return i, j


def analyse(P, T, input_of_point, wedge):
    """Counts on a tet mesh. input_of_point: array, input vertex index or -1."""
    T = np.asarray(T, dtype=np.int64)
    bad = np.zeros(len(T), bool)
    for a in range(4):
        for b in range(a):
            bad |= T[:, a] == T[:, b]
    Tg = T[~bad]
    D = dihedrals(P, Tg)
    mind = D.min(axis=1)
    under = mind < 5
    # flat cells (float volume 0): reported, counted like compute_quality_3 (not skipped)
    v = np.einsum("ij,ij->i", np.cross(P[Tg[:, 1]] - P[Tg[:, 0]], P[Tg[:, 2]] - P[Tg[:, 0]]),
                  P[Tg[:, 3]] - P[Tg[:, 0]])
    sharp = {e for e, a in wedge.items() if a < 5}
    forced = np.zeros(len(Tg), bool)
    if sharp:
        for t in np.nonzero(under)[0]:
            for c, (k, l) in enumerate(PAIRS):
                if D[t, c] < 5:
                    i, j = edge_of_pair(k, l)
                    a, b = input_of_point[Tg[t, i]], input_of_point[Tg[t, j]]
                    if a >= 0 and b >= 0 and (min(a, b), max(a, b)) in sharp:
                        forced[t] = True
                        break
    return {
        "tets": int(len(T)),
        "bad_cells": int(bad.sum()),
        "flat_cells_float": int((v == 0).sum()),
        "min_dihedral": float(mind.min()) if len(mind) else None,
        "under5": int(under.sum()),
        "under5_forced": int(forced.sum()),
        "under5_unforced": int(under.sum() - forced.sum()),
        "min_dihedral_unforced": float(mind[~forced].min()) if (~forced).any() else None,
    }


def exact_match(P, surf_pts):
    idx = {p: i for i, p in enumerate(surf_pts)}
    return np.array([idx.get(tuple(p), -1) for p in P.tolist()], dtype=np.int64)


def snap_match(P, surf_pts, tol):
    """rd_compare's snap_to_input_vertices: per-coordinate distance <= tol, nearest wins."""
    S = np.asarray(surf_pts)
    cell = 2 * tol
    grid = {}
    for i, k in enumerate(map(tuple, np.floor(S / cell).astype(np.int64).tolist())):
        grid.setdefault(k, []).append(i)
    out = np.full(len(P), -1, dtype=np.int64)
    keys = np.floor(P / cell).astype(np.int64).tolist()
    for n, k in enumerate(keys):
        best, best_d = -1, tol
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for i in grid.get((k[0] + dx, k[1] + dy, k[2] + dz), ()):
                        d = np.abs(P[n] - S[i]).max()
                        if d <= best_d:
                            best_d, best = d, i
        out[n] = best
    return out


# ------------------------------------------------------------------ readers --
def read_medit(path):
    with open(path) as f:
        toks = f.read().split()
    i = 0
    P = T = None
    while i < len(toks):
        w = toks[i]
        if w == "Vertices":
            n = int(toks[i + 1])
            P = np.array(toks[i + 2:i + 2 + 4 * n], dtype=float).reshape(n, 4)[:, :3]
            i += 2 + 4 * n
        elif w == "Triangles":
            n = int(toks[i + 1])
            i += 2 + 4 * n
        elif w == "Edges":
            n = int(toks[i + 1])
            i += 2 + 3 * n
        elif w == "Tetrahedra":
            n = int(toks[i + 1])
            T = np.array(toks[i + 2:i + 2 + 5 * n], dtype=np.int64).reshape(n, 5)[:, :4] - 1
            i += 2 + 5 * n
        else:
            i += 1
    return P, T


def read_tetgen(d):
    def lines(path):
        for s in open(path):
            s = s.split("#")[0].split()
            if s:
                yield s
    it = lines(os.path.join(d, "input.1.node"))
    n = int(next(it)[0])
    ids, P = [], []
    for _ in range(n):
        s = next(it)
        ids.append(int(s[0]))
        P.append([float(s[1]), float(s[2]), float(s[3])])
    first = ids[0]
    it = lines(os.path.join(d, "input.1.ele"))
    m = int(next(it)[0])
    T = [[int(x) - first for x in next(it)[1:5]] for _ in range(m)]
    return np.array(P), np.array(T, dtype=np.int64)


def read_gmsh2(path):
    P, T, index = [], [], {}
    with open(path) as f:
        line = f.readline()
        while line:
            s = line.strip()
            if s == "$Nodes":
                n = int(f.readline())
                for _ in range(n):
                    w = f.readline().split()
                    index[int(w[0])] = len(P)
                    P.append([float(w[1]), float(w[2]), float(w[3])])
            elif s == "$Elements":
                n = int(f.readline())
                for _ in range(n):
                    w = f.readline().split()
                    if int(w[1]) != 4:
                        continue
                    nt = int(w[2])
                    T.append([index[int(x)] for x in w[3 + nt:7 + nt]])
            line = f.readline()
    return np.array(P), np.array(T, dtype=np.int64)


def compact(P, T):
    """Drop points used by no tet (mesh_from_tet_soup does)."""
    used = np.unique(T)
    remap = np.full(len(P), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    return P[used], remap[T]


# ---------------------------------------------------------------- runners ---
def run(cmd, cwd, timeout, log):
    t0 = time.time()
    with open(log, "w") as lf:
        try:
            p = subprocess.run(NICE + cmd, cwd=cwd, stdout=lf, stderr=subprocess.STDOUT,
                               stdin=subprocess.DEVNULL, timeout=timeout)
            rc = p.returncode
        except subprocess.TimeoutExpired:
            rc = "timeout"
    return rc, time.time() - t0


def tail(log, n=2):
    try:
        ls = [l.strip() for l in open(log, errors="replace") if l.strip()]
        return " / ".join(ls[-n:])
    except OSError:
        return ""


def g17(x):
    return "%.17g" % x


def run_tetgen(surf_pts, faces, outdir, timeout):
    d = tempfile.mkdtemp(prefix="rd_tetgen", dir=outdir)
    with open(os.path.join(d, "input.off"), "w") as os_:
        os_.write("OFF\n%d %d 0\n" % (len(surf_pts), len(faces)))
        for p in surf_pts:
            os_.write("%s %s %s\n" % tuple(g17(x) for x in p))
        for f in faces:
            os_.write("3 %d %d %d\n" % f)
    log = os.path.join(d, "tetgen.log")
    rc, secs = run(["tetgen", "-pY", "input.off"], d, timeout, log)
    res = {"command": "tetgen -pY input.off", "seconds": secs}
    if rc != 0:
        res["status"] = "timeout" if rc == "timeout" else "failed: exit %s: %s" % (rc, tail(log))
        return res, None, d
    try:
        P, T = read_tetgen(d)
    except Exception as e:  # noqa
        res["status"] = "failed: %s" % e
        return res, None, d
    res["status"] = "ok"
    return res, (P, T), d


def run_gmsh(surf_pts, faces, g, outdir, timeout):
    S = np.asarray(surf_pts)
    side = float((S.max(axis=0) - S.min(axis=0)).max())
    h = side / g
    d = tempfile.mkdtemp(prefix="rd_gmsh", dir=outdir)
    with open(os.path.join(d, "surface.msh"), "w") as o:
        o.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%d\n" % len(surf_pts))
        for n, p in enumerate(surf_pts, 1):
            o.write("%d %s %s %s\n" % (n, g17(p[0]), g17(p[1]), g17(p[2])))
        o.write("$EndNodes\n$Elements\n%d\n" % len(faces))
        for e, f in enumerate(faces, 1):
            o.write("%d 2 2 1 1 %d %d %d\n" % (e, f[0] + 1, f[1] + 1, f[2] + 1))
        o.write("$EndElements\n")
    with open(os.path.join(d, "model.geo"), "w") as o:
        o.write('Merge "surface.msh";\nSurface Loop(1) = {1};\nVolume(1) = {1};\nPhysical Volume(1) = {1};\n')
    clmax = "%.12g" % h
    cmd = ["gmsh", "-3", "model.geo", "-o", "volume.msh", "-format", "msh2", "-clmax", clmax, "-nt", "1"]
    log = os.path.join(d, "gmsh.log")
    rc, secs = run(cmd, d, timeout, log)
    res = {"command": " ".join(cmd), "seconds": secs}
    if rc != 0:
        res["status"] = "timeout" if rc == "timeout" else "failed: exit %s: %s" % (rc, tail(log))
        return res, None, d
    try:
        P, T = read_gmsh2(os.path.join(d, "volume.msh"))
        if len(T) == 0:
            raise RuntimeError("gmsh wrote no tetrahedron (%s)" % tail(log))
    except Exception as e:  # noqa
        res["status"] = "failed: %s" % e
        return res, None, d
    res["status"] = "ok"
    return res, (P, T), d


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("input")
    ap.add_argument("outdir")
    ap.add_argument("--g", type=int, default=20)
    ap.add_argument("--peer-timeout", type=float, default=120)
    ap.add_argument("--rd-timeout", type=float, default=900)
    ap.add_argument("--keep", action="store_true", help="keep the peers' temp dirs")
    a = ap.parse_args()
    os.makedirs(a.outdir, exist_ok=True)
    out = {"input": os.path.basename(a.input), "g": a.g}

    # 1. revised
    mesh = os.path.join(a.outdir, "revised.mesh")
    surf = os.path.join(a.outdir, "surface.off")
    for f in (mesh, surf):
        if os.path.exists(f):
            os.remove(f)
    cmd = [os.path.join(BIN, "rd_mesh"), a.input, "--algorithm", "revised", "--granularity", str(a.g),
           "--quiet", "--report", "json", "--output", mesh, "--save-surface", surf]
    t0 = time.time()
    try:
        p = subprocess.run(NICE + cmd, capture_output=True, text=True, timeout=a.rd_timeout)
        rc, stdout, stderr = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired:
        rc, stdout, stderr = "timeout", "", ""
    rev = {"command": " ".join(cmd[:6]) + " --quiet --report json --output revised.mesh "
                      "--save-surface surface.off",
           "rc": rc, "seconds": time.time() - t0, "stderr": stderr.strip()[-2000:]}
    out["revised"] = rev
    if rc == "timeout":
        rev["status"] = "timeout"
    else:
        # rc 1 with "mesher failed": the surface was not kept (FAILED); the JSON report of the
        # failed mesh is still printed. rc 1 may also come with "produced an invalid mesh".
        failed = "mesher failed" in stderr
        rev["status"] = "FAILED" if failed else ("ok" if rc == 0 else "error")
        rev["invalid"] = "produced an invalid mesh" in stderr
        try:
            rep = json.loads(stdout)["reports"][0]
            rev["report"] = {"tets": rep["mesh"]["output_tets"], "under5": rep["slivers"]["min_dihedral_below_5"],
                             "min_dihedral": rep["dihedral"]["min_deg"], "valid": rep["validity"]["valid"],
                             "facet_preservation": rep["boundary"]["facet_preservation"],
                             "input_facets": rep["boundary"]["input_facets"]}
        except Exception as e:  # noqa
            rev["report_error"] = str(e)
    if not os.path.exists(surf):
        # rd_mesh writes the surface only after a run it accepts: take it from a
        # Space-Disassembling run (same read_surface, same --save-surface).
        scmd = [os.path.join(BIN, "rd_mesh"), a.input, "--algorithm", "space", "--granularity", str(a.g),
                "--quiet", "--report", "json", "--save-surface", surf]
        subprocess.run(NICE + scmd, capture_output=True, text=True, timeout=a.rd_timeout)
        out["surface_from"] = " ".join(scmd[:6]) + " --quiet --report json --save-surface surface.off"
    if not os.path.exists(surf):
        out["error"] = "no surface written"
        json.dump(out, open(os.path.join(a.outdir, "result.json"), "w"), indent=1)
        return
    surf_pts, faces = read_off(surf)
    out["facets"] = len(faces)
    out["vertices"] = len(surf_pts)
    wedge = wedge_angles(surf_pts, faces)
    # dihedral_bound.py as the issue states it (run on the surface read_surface made)
    bp = subprocess.run(["/usr/bin/python3", BOUND_SCRIPT, surf], capture_output=True, text=True)
    out["bound"] = {"stdout": bp.stdout.strip(), "rc": bp.returncode,
                    "min_wedge": min(wedge.values()),
                    "edges_under5": sum(1 for x in wedge.values() if x < 5)}
    if os.path.exists(mesh):
        P, T = read_medit(mesh)
        m = exact_match(P, surf_pts)
        rev["analysis"] = analyse(P, T, m, wedge)
        rev["analysis"]["input_vertices_matched"] = int((m >= 0).sum())
        os.remove(mesh)  # large; the numbers are kept

    S = np.asarray(surf_pts)
    tol = 1e-10 * float(np.linalg.norm(S.max(axis=0) - S.min(axis=0)))
    for name, runner in (("tetgen", lambda: run_tetgen(surf_pts, faces, a.outdir, a.peer_timeout)),
                         ("gmsh", lambda: run_gmsh(surf_pts, faces, a.g, a.outdir, a.peer_timeout))):
        res, meshpt, d = runner()
        if meshpt is not None:
            P, T = compact(*meshpt)
            m = snap_match(P, surf_pts, tol)
            res["analysis"] = analyse(P, T, m, wedge)
            res["analysis"]["input_vertices_matched"] = int((m >= 0).sum())
        out[name] = res
        if not a.keep:
            shutil.rmtree(d, ignore_errors=True)
    json.dump(out, open(os.path.join(a.outdir, "result.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
