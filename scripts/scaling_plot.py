#!/usr/bin/env python3
"""The table, the log-log slopes and the plot of bench_scaling's JSON.

usage: scaling_plot.py SCALING.json OUT.png

Prints a Markdown table (one row per mesher and input: tets, seconds, us per
tet, peak MB, bytes per tet, the time against the revised process at one
thread) and, per mesher, the least-squares slope of log(time) against
log(tets) over the elephant series (subdivided 0 to 3 times); O(n log n)
gives a slope just above 1 (about 1.1 from 1e4 to 1e6). Then gnuplot draws
time against tets on log-log axes, every mesher and input, into OUT.png.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

# benchmark family and thread argument -> legend
MESHERS = [
    ("BM_rd_mesh", "1", "revised (rd_mesh, 1 thread)"),
    ("BM_rd_mesh", "2", "revised (rd_mesh, 2 threads)"),
    ("BM_tetgen_pY", "1", "tetgen -pY"),
    ("BM_gmsh_hxt", "1", "Gmsh HXT (-nt 1)"),
    ("BM_gmsh_hxt", "2", "Gmsh HXT (-nt 2)"),
]
UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def read(path):
    with open(path) as f:
        data = json.load(f)
    runs = {}
    for b in data["benchmarks"]:
        if b.get("error_occurred") or b.get("run_type") == "aggregate":
            continue
        parts = b["name"].split("/")
        key = (parts[0], parts[2] if len(parts) > 2 and parts[2].isdigit() else "1")
        seconds = b["real_time"] * UNIT[b.get("time_unit", "ns")]
        runs.setdefault(key, []).append(
            {
                "input": b.get("label", parts[1]),
                "tets": b.get("tets", 0.0),
                "seconds": seconds,
                "peak_MB": b.get("peak_MB", 0.0),
                "bytes_per_tet": b.get("bytes_per_tet", 0.0),
            }
        )
    return runs


def slope(points):
    """Least-squares slope of log(seconds) against log(tets)."""
    pts = [(math.log(p["tets"]), math.log(p["seconds"])) for p in points if p["tets"] > 0 and p["seconds"] > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    sxy = sum((x - mx) * (y - my) for x, y in pts)
    return sxy / sxx if sxx > 0 else float("nan")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    runs = read(sys.argv[1])
    base = {p["input"]: p["seconds"] for p in runs.get(("BM_rd_mesh", "1"), [])}
    print("| mesher | input | tets | s | us/tet | peak MB | bytes/tet | time / revised (1 thread) |")
    print("|---|---|---|---|---|---|---|---|")
    for family, threads, legend in MESHERS:
        for p in runs.get((family, threads), []):
            ratio = p["seconds"] / base[p["input"]] if base.get(p["input"]) else float("nan")
            us = 1e6 * p["seconds"] / p["tets"] if p["tets"] else float("nan")
            print(
                f"| {legend} | {p['input']} | {p['tets']:.0f} | {p['seconds']:.3f} | {us:.1f} | "
                f"{p['peak_MB']:.1f} | {p['bytes_per_tet']:.0f} | {ratio:.3f} |"
            )
    print()
    print("log-log slope of time against tets, elephant subdivided 0 to 3 times:")
    for family, threads, legend in MESHERS:
        series = [p for p in runs.get((family, threads), []) if p["input"].startswith("elephant_")]
        if series:
            lo = min(p["tets"] for p in series)
            hi = max(p["tets"] for p in series)
            print(f"  {legend}: {slope(series):.3f} ({len(series)} points, {lo:.0f} to {hi:.0f} tets)")

    with tempfile.TemporaryDirectory() as tmp:
        plots = []
        for i, (family, threads, legend) in enumerate(MESHERS):
            points = runs.get((family, threads), [])
            if not points:
                continue
            for part, keep in (("elephant", True), ("others", False)):
                chosen = [p for p in points if p["input"].startswith("elephant_") == keep]
                if not chosen:
                    continue
                name = os.path.join(tmp, f"{i}_{part}.dat")
                with open(name, "w") as f:
                    for p in sorted(chosen, key=lambda p: p["tets"]):
                        f.write(f"{p['tets']} {p['seconds']} {p['input']}\n")
                style = "linespoints" if keep else "points"
                title = f"{legend}, elephant series" if keep else f"{legend}, femur / armadillo / liver"
                plots.append(f"'{name}' using 1:2 with {style} lt {i + 1} pt {7 if keep else 5} title '{title}'")
        script = "\n".join(
            [
                "set terminal pngcairo noenhanced size 1100,750 font ',11'",
                f"set output '{sys.argv[2]}'",
                "set logscale xy",
                "set grid",
                "set key bottom right",
                "set xlabel 'output tets'",
                "set ylabel 'wall time of the process [s]'",
                "set title 'Time against tets (bench_scaling; elephant subdivided 0-3 times, g doubled per level)'",
                "plot " + ", \\\n  ".join(plots),
            ]
        )
        subprocess.run(["gnuplot"], input=script, text=True, check=True)
    print(f"wrote {sys.argv[2]}")


if __name__ == "__main__":
    main()
