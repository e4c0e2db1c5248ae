#!/usr/bin/env python3
"""The corpus table of docs/PERFORMANCE.md: every corpus case in points per second against
the original interpreter, from one run of hfx_bench.

Usage: python3 bench/corpus_table.py build/bench/hfx_bench [min_time] [repetitions]

It runs hfx_bench's ScalarPoints, BatchDouble, BatchFloat, GridShape and GridTexture
benchmarks (1 thread) and prints a Markdown table: random points (scalar, batch double, batch float) and
grid points (the octree sampler on a 128-point grid over the case's box, F only and F with
s[]), each best figure divided by the original interpreter's points per second. Each
benchmark runs `repetitions` times (default 3) in random order and the median is reported:
the shared machine's speed drifts by up to 2x over minutes, which a single pass over the
cases turns into noise between rows.

The original's figure: ../shared/bench/README.md gives five models (sphere and CSG 3-10 M,
the upper end used; gyroid 2.3 M; superellipsoid + torus + soft 0.42 M; gear 0.17 M). For
the other cases it is estimated two ways, each calibrated on the three models with one
figure (the gyroid, the superellipsoid model, the gear) by the fastest rate among them,
which favours the original, and capped at 10 M points/s:
* by nodes: the syntax nodes a tree-walking interpreter evaluates per point
  (Tape::interpreted_nodes: every array-literal element, unrolled iteration, if-test; a
  library call counts as one node, i.e. as free): the gear's 246 M nodes/s;
* by ops: the ops of hfx's optimised tape: the superellipsoid model's 102 M ops/s.
The node estimate models the original, which recomputes everything per point (arrays,
locals, every condition: ../shared/reference/hyperfun_language.md), without crediting it
hfx's constant folding; the op estimate charges it for hfx's expansions of library calls
that the original runs as compiled C. Both ratios are printed.
"""
import csv
import io
import subprocess
import sys

GIVEN = {
    "bench_s1_sphere": (10e6, "3-10 M (given; 10 M used)"),
    "bench_s2_csg": (10e6, "3-10 M (given; 10 M used)"),
    "bench_s4_gyroid": (2.3e6, "2.3 M (given)"),
    "doc_sample_superell_torus_soft": (0.42e6, "0.42 M (given)"),
    "bench_c1_gear": (0.17e6, "0.17 M (given)"),
}


# The models with one figure calibrate the estimates; the sphere/CSG figure is a range for
# two models (with its upper end for both, the CSG would give 540 M nodes/s and 150 M ops/s).
CALIBRATION = ("bench_s4_gyroid", "doc_sample_superell_torus_soft", "bench_c1_gear")


def calibrated_rate(rows, counter):
    """The fastest per-unit rate (units/s) of the calibration models."""
    rates = [GIVEN[c][0] * float(rows[c]["BatchFloat"][counter]) for c in CALIBRATION if c in rows]
    return max(rates) if rates else 0.0


def original(case, units, rate):
    if case in GIVEN:
        return GIVEN[case]
    est = min(10e6, rate / units) if units > 0 else 10e6
    return est, f"{est / 1e6:.3g} M"


def mega(v):
    return f"{v / 1e6:.3g} M"


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    min_time = sys.argv[2] if len(sys.argv) > 2 else "0.1"
    repetitions = sys.argv[3] if len(sys.argv) > 3 else "3"
    rows = {}
    # Two runs: the CSV reporter wants the same counters in every row of one run.
    for pattern in ("^(ScalarPoints|BatchDouble|BatchFloat)/", "^(GridShape|GridTexture)/"):
        out = subprocess.run([sys.argv[1], f"--benchmark_filter={pattern}", f"--benchmark_min_time={min_time}",
                              f"--benchmark_repetitions={repetitions}", "--benchmark_enable_random_interleaving=true",
                              "--benchmark_report_aggregates_only=true", "--benchmark_format=csv"],
                             check=True, capture_output=True, text=True).stdout
        for r in csv.DictReader(io.StringIO(out[out.index("name,"):])):
            name = r["name"].strip('"')
            if not name.endswith("_median"):
                continue
            kind, case = name[: -len("_median")].split("/", 1)
            rows.setdefault(case, {})[kind] = r
    node_rate = calibrated_rate(rows, "nodes")
    op_rate = calibrated_rate(rows, "tape")
    print(f"Calibrated rates: {node_rate / 1e6:.0f} M nodes/s, {op_rate / 1e6:.0f} M ops/s.")
    print()
    print("| case | ops | nodes | native calls | scalar | batch double | batch float | grid, F | grid, F and s[] "
          "| original by nodes | by ops | random / original (nodes, ops) | grid / original (nodes, ops) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    hits = {"point_nodes": 0, "grid_nodes": 0, "point_ops": 0, "grid_ops": 0}
    total = 0
    for case in sorted(rows):
        d = rows[case]
        rate = lambda k: float(d[k]["items_per_second"]) if k in d and d[k]["items_per_second"] else 0.0
        ops = float(d["BatchFloat"]["tape"])
        nodes = float(d["BatchFloat"]["nodes"])
        calls = int(float(d["BatchFloat"]["calls"]))
        by_nodes, nodes_text = original(case, nodes, node_rate)
        by_ops, ops_text = original(case, ops, op_rate)
        if case in GIVEN:
            ops_text = "(given)"
        best_point = max(rate("ScalarPoints"), rate("BatchDouble"), rate("BatchFloat"))
        grid = min(rate("GridShape"), rate("GridTexture")) if "GridShape" in d else 0.0
        total += 1
        hits["point_nodes"] += best_point >= 100 * by_nodes
        hits["point_ops"] += best_point >= 100 * by_ops
        hits["grid_nodes"] += grid >= 100 * by_nodes
        hits["grid_ops"] += grid >= 100 * by_ops
        grid_cells = f"{mega(rate('GridShape'))} | {mega(rate('GridTexture'))}" if grid else "— | —"
        grid_ratio = f"{grid / by_nodes:.0f}×, {grid / by_ops:.0f}×" if grid else "—"
        print(f"| {case} | {ops:.0f} | {nodes:.0f} | {calls} | {mega(rate('ScalarPoints'))} | "
              f"{mega(rate('BatchDouble'))} | {mega(rate('BatchFloat'))} | {grid_cells} | {nodes_text} | {ops_text} | "
              f"{best_point / by_nodes:.0f}×, {best_point / by_ops:.0f}× | {grid_ratio} |")
    print()
    print(f"100× the original, of {total} cases: on random points {hits['point_nodes']} (node estimate) and "
          f"{hits['point_ops']} (op estimate); on grids (the smaller of the two grid figures) "
          f"{hits['grid_nodes']} and {hits['grid_ops']}.")


if __name__ == "__main__":
    main()
