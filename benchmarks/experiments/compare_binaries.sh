#!/usr/bin/env bash
# A/B (or A/B/C...) of Google Benchmark binaries on a shared, noisy machine: runs each binary in
# turn, ROUNDS times (A B C A B C ...), with --benchmark_repetitions=REPETITIONS, and prints per
# benchmark and binary the minimum and the median over every repetition of every round of the
# counter time_per_tet (ns; wall or CPU time as the benchmark measures), else of the real time per
# iteration (in the benchmark's unit). Runs that errored or were skipped are left out.
# Interleaving puts every binary under the same mix of load; the minimum is a second estimate,
# since other jobs on the cores only ever add time.
# Usage: benchmarks/experiments/compare_binaries.sh [--repetitions N] FILTER ROUNDS BINARY...
# Example (a build of the old tree in build-old, the current one in build):
#   OPENBLAS_NUM_THREADS=1 benchmarks/experiments/compare_binaries.sh \
#     'LowerTriangle/n:(4|8|12)/threads' 3 build-old/benchmarks/fem_benchmarks build/benchmarks/fem_benchmarks
# Binaries are told apart by their path. Needs python3 (standard library only).
set -euo pipefail
repetitions=5
if [[ "${1:-}" == --repetitions ]]; then repetitions=$2; shift 2; fi
if (($# < 3)); then
  echo "usage: compare_binaries.sh [--repetitions N] FILTER ROUNDS BINARY..." >&2
  exit 2
fi
filter=$1
rounds=$2
shift 2
for binary in "$@"; do
  [[ -x "$binary" ]] || { echo "compare_binaries.sh: $binary is not an executable" >&2; exit 1; }
done
for ((round = 1; round <= rounds; ++round)); do
  for binary in "$@"; do
    # The JSON goes to the pipe; the benchmark's own messages (its context, errors) stay on stderr.
    json=$("$binary" --benchmark_filter="$filter" --benchmark_repetitions="$repetitions" --benchmark_format=json) || {
      echo "compare_binaries.sh: $binary failed (exit $?)" >&2; exit 1; }
    python3 -c '
import json, sys
text = sys.stdin.read()
runs = json.loads(text)["benchmarks"] if text.strip().startswith("{") else []  # nothing matched
for run in runs:
    if run.get("run_type") != "iteration" or run.get("error_occurred") or run.get("skipped"):
        continue
    if "time_per_tet" in run:
        value, unit = run["time_per_tet"] * 1e9, "ns/tet"
    else:
        value, unit = run["real_time"], run.get("time_unit", "ns")
    print(sys.argv[1], run["run_name"], unit, repr(value), sep="\t")
' "$binary" <<<"$json"
  done
done | python3 -c '
import collections, statistics, sys
values = collections.defaultdict(list)
units = collections.defaultdict(set)
order = []
for line in sys.stdin:
    binary, name, unit, value = line.rstrip("\n").split("\t")
    if name not in order:
        order.append(name)
    values[(name, binary)].append(float(value))
    units[name].add(unit)
binaries = list(dict.fromkeys(sys.argv[1:]))
if not order:
    sys.exit("compare_binaries.sh: no benchmark matched the filter")
print("| benchmark | unit | binary | min | median | runs |")
print("|---|---|---|---|---|---|")
for name in order:
    if len(units[name]) > 1:
        sys.exit(f"compare_binaries.sh: {name} is in different units in different binaries: {sorted(units[name])}")
    for binary in binaries:
        v = values.get((name, binary))
        if v:
            print(f"| {name} | {next(iter(units[name]))} | {binary} | {min(v):.4g} | {statistics.median(v):.4g} | {len(v)} |")
' "$@"
