"""Checks rd_compare's output:
compare_cli_check.py TABLE.md TABLE.csv [--peers-installed] [--absent A,B] [--failed C,D]

The markdown table has every row and column of the paper's Table 1 as
rd_compare measures it, numbers in the columns of the meshers that ran, and
the CSV parses and agrees with it."""
import csv
import sys

COLUMNS = ["space", "revised", "traditional", "Mesh_3", "TetGen -pY", "TetGen -pq1.414", "Gmsh"]
ROWS = ["status", "output points", "output tets", "time [s]", "slivers: edge SD/mean > 0.25 (paper)",
        "slivers: min dihedral < 5 deg", "slivers: min dihedral < 10 deg", "interior tets",
        "input vertices preserved", "input vertices preserved [%]", "input facets preserved",
        "input facets preserved [%]", "min dihedral [deg]", "min radius ratio (3r/R)", "mean radius ratio",
        "Hausdorff distance", "Hausdorff / bbox diagonal", "volume error [%]", "critical time step [s]",
        "smallest element step [s]", "CG iterations", "tets inverted by the push"]
CSV_KEYS = ["input", "granularity", "mesher", "status", "mesh.output_points", "mesh.output_tets", "time.seconds",
            "slivers.edge_sd", "slivers.min_dihedral_below_5", "slivers.min_dihedral_below_10", "mesh.interior_tets",
            "boundary.input_vertices_preserved", "boundary.vertex_preservation", "boundary.input_facets_preserved",
            "boundary.facet_preservation", "dihedral.min_deg", "shape.min_radius_ratio", "shape.mean_radius_ratio",
            "boundary.hausdorff_distance", "boundary.hausdorff_over_diagonal", "volume.volume_error",
            "simulation.critical_time_step", "simulation.min_element_time_step", "simulation.cg_iterations",
            "simulation.inverted_tets", "command"]


def fail(why):
    print("FAIL: " + why)
    sys.exit(1)


def cells(line):
    line = line.strip()
    if not (line.startswith("|") and line.endswith("|")):
        fail("not a table line: " + line)
    return [c.strip() for c in line[1:-1].replace("\\|", "\x00").split("|")]


def main():
    table_path, csv_path = sys.argv[1], sys.argv[2]
    peers_installed = "--peers-installed" in sys.argv
    absent, failed = [], []
    if "--absent" in sys.argv:
        absent = sys.argv[sys.argv.index("--absent") + 1].split(",")
    if "--failed" in sys.argv:
        failed = sys.argv[sys.argv.index("--failed") + 1].split(",")

    lines = open(table_path, encoding="utf-8").read().splitlines()
    start = [i for i, l in enumerate(lines) if l.startswith("| criterion |")]
    if len(start) != 1:
        fail("expected one table, found %d" % len(start))
    i = start[0]
    header = cells(lines[i])
    if header[1:] != COLUMNS:
        fail("columns %s, expected %s" % (header[1:], COLUMNS))
    if not all(c.startswith("---") for c in cells(lines[i + 1])):
        fail("no separator line under the header")
    table = {}
    for line in lines[i + 2:]:
        if not line.startswith("|"):
            break
        row = cells(line)
        if len(row) != len(COLUMNS) + 1:
            fail("row '%s' has %d cells" % (row[0], len(row)))
        table[row[0]] = dict(zip(COLUMNS, row[1:]))
    if list(table) != ROWS:
        fail("rows %s, expected %s" % (list(table), ROWS))

    for col in COLUMNS:
        status = table["status"][col]
        if col in absent:
            if not status.startswith("absent"):
                fail("%s: status '%s', expected absent" % (col, status))
            continue
        if col in failed:
            if not status.startswith("failed: "):
                fail("%s: status '%s', expected failed" % (col, status))
            if any(table[r][col] != "—" for r in ROWS[1:] if r != "time [s]"):
                fail("%s failed but shows numbers" % col)
            continue
        if status not in ("ok",) and not status.startswith("invalid"):
            if col in ["space", "revised", "traditional", "Mesh_3"] or peers_installed:
                fail("%s did not run: %s" % (col, status))
            continue
        for r in ROWS[1:]:
            v = table[r][col]
            if v != "n/a":
                float(v)  # a number
        if int(table["output tets"][col]) <= 0:
            fail("%s: no tets" % col)
        # The element eigenvalue theorem: no element's own step is above the global one.
        step, element = table["critical time step [s]"][col], table["smallest element step [s]"][col]
        if step == "n/a" or element == "n/a" or float(element) > float(step) * 1.001:
            fail("%s: critical step %s, smallest element step %s" % (col, step, element))
        if int(table["CG iterations"][col]) <= 0:
            fail("%s: no CG iterations" % col)
    if peers_installed:
        # -pY and Gmsh keep the surface: every input facet is a boundary facet
        # (also checks that their output was read back exactly).
        for col in ["TetGen -pY", "Gmsh"]:
            if table["input facets preserved [%]"][col] != "100":
                fail("%s keeps %s%% of the input facets" % (col, table["input facets preserved [%]"][col]))

    with open(csv_path, newline="", encoding="utf-8") as f:
        records = list(csv.DictReader(f))
    if not records or list(records[0].keys()) != CSV_KEYS:
        fail("CSV header %s, expected %s" % (list(records[0].keys()) if records else None, CSV_KEYS))
    if [r["mesher"] for r in records] != COLUMNS:
        fail("CSV meshers %s" % [r["mesher"] for r in records])
    for r in records:
        col = r["mesher"]
        if r["status"] != table["status"][col].replace("\\|", "|"):
            fail("%s: CSV status '%s' differs from the table's" % (col, r["status"]))
        if r["status"] == "ok":
            if int(r["mesh.output_tets"]) != int(table["output tets"][col]):
                fail("%s: CSV tets %s, table %s" % (col, r["mesh.output_tets"], table["output tets"][col]))
            for k in CSV_KEYS[4:-1]:
                if r[k] != "":
                    float(r[k])
    print("table and CSV check: %d rows x %d columns, %d CSV records" % (len(ROWS), len(COLUMNS), len(records)))


main()
