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

The original's figure: ../shared/bench/README.md gives four models (sphere/CSG 3-10 M, the
upper end used; gyroid 2.3 M; superellipsoid + torus + soft 0.42 M; gear 0.17 M). For the
other cases it is estimated from the fastest per-op rate among those (about 100 M ops/s):
100 M / ops points/s, capped at 10 M. The estimate favours the original.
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


def original(case, ops):
    if case in GIVEN:
        return GIVEN[case]
    rate = min(10e6, 100e6 / ops) if ops > 0 else 10e6
    return rate, f"{rate / 1e6:.3g} M (est.)"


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
    print("| case | ops | native calls | scalar | batch double | batch float | grid, F | grid, F and s[] "
          "| original (points/s) | random points / original | grid / original |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    point_hits = grid_hits = total = 0
    for case in sorted(rows):
        d = rows[case]
        rate = lambda k: float(d[k]["items_per_second"]) if k in d and d[k]["items_per_second"] else 0.0
        ops = float(d["BatchFloat"]["tape"])
        calls = int(float(d["BatchFloat"]["calls"]))
        orig, orig_text = original(case, ops)
        best_point = max(rate("ScalarPoints"), rate("BatchDouble"), rate("BatchFloat"))
        grid = min(rate("GridShape"), rate("GridTexture")) if "GridShape" in d else 0.0
        total += 1
        point_hits += best_point >= 100 * orig
        grid_hits += grid >= 100 * orig
        grid_cells = f"{mega(rate('GridShape'))} | {mega(rate('GridTexture'))}" if grid else "— | —"
        grid_ratio = f"{grid / orig:.0f}×" if grid else "—"
        print(f"| {case} | {ops:.0f} | {calls} | {mega(rate('ScalarPoints'))} | {mega(rate('BatchDouble'))} | "
              f"{mega(rate('BatchFloat'))} | {grid_cells} | {orig_text} | {best_point / orig:.0f}× | {grid_ratio} |")
    print()
    print(f"{point_hits} of {total} cases reach 100× the original on random points, "
          f"{grid_hits} of {total} on grids (the smaller of the two grid figures).")


if __name__ == "__main__":
    main()
