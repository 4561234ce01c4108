#!/usr/bin/env bash
# Micro-benchmark report (issue 5, item 5): runs fem_benchmarks and cutting_benchmarks (Google
# Benchmark, JSON, 3 repetitions, medians) and writes, under OUT (default
# benchmarks/results/microbenchmarks):
#   fem_benchmarks.json, cutting_benchmarks.json   the raw results
#   report.md                                      the tables, issue 3's VegaFEM reference set beside
#                                                  ours, the machine and the exact commands
# Usage: benchmarks/experiments/microbenchmarks.sh [--build DIR] [--out DIR] [--repetitions N]
#        [--filter REGEX]
# Needs python3 (standard library only). Takes a few minutes on 2 cores; run it on a quiet machine
# (the load average is recorded because other jobs skew the times).
set -euo pipefail
arguments="$*"
cd "$(dirname "$0")/../.."
build=build
out=benchmarks/results/microbenchmarks
repetitions=3
filter=.
while (($#)); do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --repetitions) repetitions=$2; shift 2 ;;
    --filter) filter=$2; shift 2 ;;
    *) echo "microbenchmarks.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
for exe in fem_benchmarks cutting_benchmarks; do
  [[ -x "$build/benchmarks/$exe" ]] || {
    echo "microbenchmarks.sh: $build/benchmarks/$exe not built (cmake --build $build --target $exe)" >&2; exit 1; }
done
mkdir -p "$out"

# OpenBLAS (inside CHOLMOD) spins its threads while waiting; on a shared 2-core machine that
# costs far more wall time than it saves (measured: a 3.8k-tet CHOLMOD step took 671 ms wall for
# 35 ms of CPU). One thread unless the caller says otherwise; the report records it.
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
start=$(date +%s)
commands=()
for exe in fem_benchmarks cutting_benchmarks; do
  command=("$build/benchmarks/$exe" --benchmark_format=json --benchmark_repetitions="$repetitions"
           --benchmark_report_aggregates_only=true --benchmark_filter="$filter")
  commands+=("${command[*]} > $out/$exe.json")
  echo "microbenchmarks: ${command[*]}" >&2
  nice "${command[@]}" > "$out/$exe.json"
done
seconds=$(($(date +%s) - start))
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

{
  echo "# Micro-benchmarks: FEM kernels, assembly, solvers, cut step, local update"
  echo
  echo "Made by \`benchmarks/experiments/microbenchmarks.sh${arguments:+ $arguments}\` on $(date -u '+%Y-%m-%d %H:%M UTC'), in ${seconds} s."
  echo
  echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc --all) cores"\
       "($(lscpu | sed -n 's/^Thread(s) per core: *//p') thread(s) per core), $(free -g | awk '/^Mem:/{print $2}') GiB,"\
       "$(uname -sr). Load average (1, 5, 15 min) before: $load_before; after: $load_after"\
       "(the machine is shared: a load above the core count inflates the times)."
  echo
  echo "Commands (medians of $repetitions repetitions; times are wall clock; OPENBLAS_NUM_THREADS=$OPENBLAS_NUM_THREADS):"
  echo
  for c in "${commands[@]}"; do echo "    $c"; done
  echo
  python3 benchmarks/experiments/microbenchmark_report.py "$out/fem_benchmarks.json" "$out/cutting_benchmarks.json"
} > "$out/report.md"
echo "microbenchmarks: wrote $out/report.md" >&2
