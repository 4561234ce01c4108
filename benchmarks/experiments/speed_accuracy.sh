#!/usr/bin/env bash
# Speed against accuracy (issue 5, item 3): runs speed_accuracy (the kidney cut scene with one knob
# changed at a time: integrator, linear solver and tolerance, dt, cutting variant) and writes, under
# OUT (default benchmarks/results/speed-accuracy):
#   speed_accuracy.csv      one row per run: ms per step, error against the reference, Pareto flag
#   pareto.png              time per step against error, the Pareto front drawn
#   report.md               machine, command, the table
# Usage: benchmarks/experiments/speed_accuracy.sh [--build DIR] [--out DIR] [--full] [DRIVER OPTIONS]
#   Default: the first 0.4 s of the scene (the blade is half way through), without sundials-arkode;
#   --full: the whole scene (1 s) and sundials-arkode too (its adaptive steps take many minutes).
#   Needs gnuplot.
set -euo pipefail
arguments="$*"
cd "$(dirname "$0")/../.."
build=build
out=benchmarks/results/speed-accuracy
duration=(--duration 0.4)
driver_options=()
while (($#)); do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --full) duration=(--integrators backward-euler-newton,sundials-arkode,symplectic-euler,central-difference); shift ;;
    *) driver_options+=("$1"); shift ;;
  esac
done
driver=$build/benchmarks/experiments/speed_accuracy
[[ -x $driver ]] || { echo "speed_accuracy.sh: $driver not built (cmake --build $build --target speed_accuracy)" >&2; exit 1; }
mkdir -p "$out"

# Small systems: OpenBLAS / OpenMP threads inside CHOLMOD only spin on a shared 2-core machine.
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1} OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
start=$(date +%s)
command=("$driver" --out "$out" "${duration[@]}" "${driver_options[@]}")
echo "speed_accuracy.sh: ${command[*]}" >&2
nice "${command[@]}"
seconds=$(($(date +%s) - start))
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

dat=$out/speed_accuracy.dat
mapfile -t knobs < <(sed -n 's/^# //p' "$dat")
plots=()
for i in "${!knobs[@]}"; do
  plots+=("'$dat' index $i using 1:2 with points pt 7 ps 1.5 lc $((i + 1)) title '${knobs[$i]}'")
  # Solver and variant runs crowd together: label only their Pareto points.
  label=3
  [[ ${knobs[$i]} == solver || ${knobs[$i]} == variant ]] && label='($4 == 1 ? stringcolumn(3) : "")'
  plots+=("'$dat' index $i using 1:2:$label with labels offset 0.8,0.6 left font ',9' tc lt $((i + 1)) notitle")
done
[[ -s $out/pareto_front.dat ]] && plots+=("'$out/pareto_front.dat' using 1:2 with steps lw 1.5 dt 2 lc 'black' title 'Pareto front'")
IFS=','
plot_list="${plots[*]}"
unset IFS
gnuplot <<GNUPLOT
set terminal pngcairo size 1200,800 font ',11'
set output '$out/pareto.png'
set title 'Speed against accuracy, one knob at a time (kidney cut scene; error vs the reference run)'
set grid
set logscale xy
set format y '10^{%L}'
set xlabel 'mean CPU time per step (ms, one thread)'
set ylabel 'RMS position error / RMS displacement at the end'
set key outside right
plot $plot_list
GNUPLOT

{
  echo "# Speed against accuracy, one knob at a time"
  echo
  echo "Made by \`benchmarks/experiments/speed_accuracy.sh${arguments:+ $arguments}\` on $(date -u '+%Y-%m-%d %H:%M UTC'), in ${seconds} s."
  echo "Driver command: \`${command[*]}\` (OPENBLAS_NUM_THREADS=$OPENBLAS_NUM_THREADS, OMP_NUM_THREADS=$OMP_NUM_THREADS)."
  echo
  echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc --all) cores, load average (1, 5, 15 min)"
  echo "before: $load_before; after: $load_after (shared machine: a load above 2 inflates the times)."
  echo
  cat <<'TEXT'
The scene `scenes/kidney-hybrid-cut.json` as shipped, run with one setting changed from a base of
backward Euler + CHOLMOD at the scene's dt. Reference: dt / 4, backward Euler, CHOLMOD. Error: RMS
over the original nodes (every variant keeps them: nodes are append-only; orphaned nodes skipped)
of |x - x_ref| at the end, over the RMS reference displacement |x_ref - X|. Time: mean CPU time
of a whole step (cut + FEM update + solve; one thread, so CPU time is the work, which other jobs on
the shared machine do not inflate), its wall time, and the wall time of the cut + update part.
Pareto (on CPU time): no other run is both at least as fast and at least as accurate. Not covered: mesh resolution (one kidney mesh) and snap
threshold (snapping came after this driver; not swept yet). Variants are compared against the reference's variant, so their
"error" is mostly the difference of the cut itself, not a numerical error.

TEXT
  cat "$out/tables.md"
  echo
  echo "![Pareto](pareto.png)"
} > "$out/report.md"
rm -f "$out/tables.md"
echo "speed_accuracy.sh: wrote $out/report.md" >&2
