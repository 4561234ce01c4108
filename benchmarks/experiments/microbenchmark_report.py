#!/usr/bin/env python3
"""Markdown tables of Google Benchmark JSON results (fem_benchmarks, cutting_benchmarks), with
issue 3's VegaFEM 4.0 reference set beside ours (issue 5, item 5).

Reads the JSON files written with --benchmark_format=json (or --benchmark_out) and
--benchmark_repetitions=N --benchmark_report_aggregates_only=true, keeps the medians, and prints
markdown to stdout. Used by microbenchmarks.sh; standard library only.

usage: microbenchmark_report.py FEM_JSON CUTTING_JSON
"""

import json
import math
import re
import sys

# Issue 3, "Benchmark": VegaFEM 4.0 built -O3 on a 2-core machine of this kind, on cantilever
# beams of about 3.4k, 25k and 100k tets (E = 1e4, nu = 0.45, rho = 1000, dt = 0.01, one end
# fixed, gravity, PCG tolerance 1e-6). Milliseconds per call.
VEGA_TETS = [3400, 25000, 100000]
VEGA_MS = {
    "assembly": [3.8, 35.7, 177.0],   # force + exact tangent assembly, one thread
    "pcg-jacobi": [4.7, 47.7, 241.0],  # one implicit backward Euler step, Jacobi PCG
    "direct": [24.0, 285.0, 2436.0],   # the same with its direct solver
}
VEGA_TWO_THREAD_US_PER_TET = 0.94
ASSEMBLY_GOAL_NS_PER_TET = 100.0  # issue 3's goal, on two threads
STEP_GOAL_SPEEDUP = 5.0           # issue 3's goal for a full step at equal tolerance

# Our backward Euler step benchmarks -> the VegaFEM solver they are compared with.
REFERENCE_OF_SOLVER = {"cholmod": "direct", "eigen_ldlt": "direct", "pcg_jacobi": "pcg-jacobi",
                       "pcg_ic": "pcg-jacobi", "pcg_factor": "pcg-jacobi"}

TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def medians(path):
    with open(path) as handle:
        text = handle.read()
    # A filter that matches no benchmark leaves the file empty.
    data = json.loads(text) if text.strip() else {}
    rows = []
    for b in data.get("benchmarks", []):
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        name = b.get("run_name", b["name"])
        rows.append({
            "name": name,
            "ms": b["real_time"] * TO_MS[b.get("time_unit", "ns")],
            "cpu_ms": b["cpu_time"] * TO_MS[b.get("time_unit", "ns")],
            "counters": {k: v for k, v in b.items() if k not in STANDARD_KEYS},
            "repetitions": b.get("repetitions", 1),
        })
    return data.get("context", {}), rows


STANDARD_KEYS = {"name", "family_index", "per_family_instance_index", "run_name", "run_type",
                 "repetitions", "repetition_index", "threads", "iterations", "real_time", "cpu_time",
                 "time_unit", "aggregate_name", "aggregate_unit", "label", "error_occurred",
                 "error_message"}


def nearest_reference(tets):
    """Index of the VegaFEM beam closest in size (on a log scale)."""
    return min(range(len(VEGA_TETS)), key=lambda i: abs(math.log(tets / VEGA_TETS[i])))


def fmt(value, digits=3):
    if value is None:
        return "-"
    return f"{value:.{digits}g}"


def counters_text(counters):
    parts = []
    for key, value in counters.items():
        if key == "time_per_tet":
            parts.append(f"{key} {value * 1e9:.3g} ns")
        elif isinstance(value, float):
            parts.append(f"{key} {value:.4g}")
        else:
            parts.append(f"{key} {value}")
    return ", ".join(parts)


def fem_tables(rows):
    out = []
    assembly = [r for r in rows if re.search(r"AssembleForcesAndExactTangent/n:\d+/threads:\d+", r["name"])]
    steps = [r for r in rows if re.match(r"backward_euler_step(_direct_accuracy)?/\w+/n:\d+", r["name"])]
    if assembly:
        out.append("### Force + exact tangent assembly against VegaFEM 4.0\n")
        out.append("Per-tet times compare meshes of slightly different size (ours: make_beam_mesh; "
                   "VegaFEM's: the issue's beams of about 3.4k / 25k / 100k tets). Speed-up = VegaFEM "
                   "us/tet (one thread) / ours. Goal: at most "
                   f"{ASSEMBLY_GOAL_NS_PER_TET:.0f} ns per tet on two threads "
                   f"(VegaFEM: {VEGA_TWO_THREAD_US_PER_TET} us on two).\n")
        out.append("| benchmark | tets | ours (ms) | main-thread CPU (ms) | ours (ns/tet) | VegaFEM (ms) | VegaFEM (ns/tet) | speed-up | speed-up on CPU time | goal met |")
        out.append("|---|---|---|---|---|---|---|---|---|---|")
        for r in assembly:
            threads = int(re.search(r"threads:(\d+)", r["name"]).group(1))
            tets = r["counters"].get("tets")
            if not tets:
                continue
            i = nearest_reference(tets)
            ours_ns = r["ms"] * 1e6 / tets
            vega_ns = VEGA_MS["assembly"][i] * 1e6 / VEGA_TETS[i]
            goal = "yes" if ours_ns <= ASSEMBLY_GOAL_NS_PER_TET else "no"
            cpu_speedup = fmt(vega_ns / (r['cpu_ms'] * 1e6 / tets), 2) if threads == 1 else "-"
            out.append(f"| {r['name']} | {int(tets)} | {fmt(r['ms'])} | {fmt(r['cpu_ms'])} | {fmt(ours_ns)} | "
                       f"{fmt(VEGA_MS['assembly'][i])} | {fmt(vega_ns)} | {fmt(vega_ns / ours_ns, 2)} | {cpu_speedup} | "
                       f"{goal if threads == 2 else '(1 thread)'} |")
        out.append("")
    if steps:
        out.append("### One backward Euler step against VegaFEM 4.0\n")
        out.append("Direct solvers (cholmod, eigen_ldlt) beside VegaFEM's direct solver, PCG variants beside "
                   "its Jacobi PCG (tolerance 1e-6 in both). `backward_euler_step_direct_accuracy` runs PCG to "
                   "the direct solvers' accuracy (relative residual 1e-14; cholmod's solves reach about 1e-15, "
                   "the largest residual column) and is set beside VegaFEM's direct solver: the comparison at "
                   "equal tolerance. Speed-up per tet as above; goal: at least "
                   f"{STEP_GOAL_SPEEDUP:.0f}x.\n")
        out.append("| benchmark | tets | ours (ms) | main-thread CPU (ms) | linear iterations | largest relative residual | VegaFEM (ms) | VegaFEM solver | speed-up per tet | upper bound on CPU time | goal met |")
        out.append("|---|---|---|---|---|---|---|---|---|---|---|")
        for r in steps:
            solver = r["name"].split("/")[1]
            at_direct_accuracy = r["name"].startswith("backward_euler_step_direct_accuracy/")
            reference = "direct" if at_direct_accuracy else REFERENCE_OF_SOLVER.get(solver)
            tets = r["counters"].get("tets")
            if not tets or not reference:
                continue
            i = nearest_reference(tets)
            speedup = (VEGA_MS[reference][i] / VEGA_TETS[i]) / (r["ms"] / tets)
            # main-thread CPU time misses the second assembly thread: an upper bound
            cpu_speedup = (VEGA_MS[reference][i] / VEGA_TETS[i]) / (r["cpu_ms"] / tets)
            iterations = r["counters"].get("linear_iterations")
            residual = r["counters"].get("max_linear_residual")
            residual_text = f"{residual:.1e}" if residual is not None else "-"
            out.append(f"| {r['name']} | {int(tets)} | {fmt(r['ms'])} | {fmt(r['cpu_ms'])} | {fmt(iterations)} | {residual_text} | "
                       f"{fmt(VEGA_MS[reference][i])} | {reference} | {fmt(speedup, 2)} | {fmt(cpu_speedup, 2)} | "
                       f"{'yes' if speedup >= STEP_GOAL_SPEEDUP else 'no'} |")
        out.append("")
    return out


def all_table(title, rows):
    out = [f"### {title}: every benchmark (median of the repetitions)\n",
           "| benchmark | real time (ms) | CPU time (ms) | counters |", "|---|---|---|---|"]
    for r in rows:
        out.append(f"| {r['name']} | {fmt(r['ms'], 4)} | {fmt(r['cpu_ms'], 4)} | {counters_text(r['counters'])} |")
    out.append("")
    return out


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    lines = ["Times are wall clock (the issue's reference is too); the main-thread CPU time beside them "
             "shows how much of the wall time a loaded machine added (for one-thread benchmarks wall "
             "should equal CPU). The speed-ups use wall time; on a loaded machine the one on CPU time "
             "is the fairer one for one-thread benchmarks, and an upper bound for the steps (their "
             "assembly runs a second thread whose CPU time is not counted).\n"]
    contexts = []
    for path, title in ((argv[1], "fem_benchmarks"), (argv[2], "cutting_benchmarks")):
        context, rows = medians(path)
        contexts.append((title, context))
        if title == "fem_benchmarks":
            lines += fem_tables(rows)
        lines += all_table(title, rows)
    for title, context in contexts:
        caches = ", ".join(f"L{c['level']} {c['size'] // 1024} KiB" for c in context.get("caches", [])
                           if c.get("type") in ("Data", "Unified"))
        lines.append(f"Google Benchmark context of {title}: {context.get('num_cpus', '?')} CPUs at "
                     f"{context.get('mhz_per_cpu', '?')} MHz, caches {caches}, library build "
                     f"{context.get('library_build_type', '?')}, load average "
                     f"{', '.join(fmt(x, 3) for x in context.get('load_avg', []))}.\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
