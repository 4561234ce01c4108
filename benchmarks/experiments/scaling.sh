#!/usr/bin/env bash
# Scaling (issue 5, item 4): runs scaling_experiment (FEM step and cut step time on boxes of 768 ..
# 210 912 tets, a hand-speed blade, every cutter variant) and writes, under OUT (default
# benchmarks/results/scaling):
#   scaling.csv, fits.csv     the driver's medians and the fitted exponents (time ~ tets^p)
#   fem_step.png, cut_step.png  log-log plots with the fitted lines
#   report.md                 machine, command, the tables
# Usage: benchmarks/experiments/scaling.sh [--build DIR] [--out DIR] [--full] [DRIVER OPTIONS]
#   --full: 10 FEM steps and 24 cut steps per point instead of 3 and 12. Default: a few minutes on
#   2 cores. Needs gnuplot.
set -euo pipefail
arguments="$*"
cd "$(dirname "$0")/../.."
build=build
out=benchmarks/results/scaling
driver_options=()
while (($#)); do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) driver_options+=("$1"); shift ;;
  esac
done
driver=$build/benchmarks/experiments/scaling_experiment
[[ -x $driver ]] || { echo "scaling.sh: $driver not built (cmake --build $build --target scaling_experiment)" >&2; exit 1; }
mkdir -p "$out"

# OpenBLAS (inside CHOLMOD) spins its threads while waiting; on a shared 2-core machine that
# costs far more wall time than it saves (measured: a 3.8k-tet CHOLMOD step took 671 ms wall for
# 35 ms of CPU). One thread unless the caller says otherwise; the report records it.
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
start=$(date +%s)
command=("$driver" --out "$out" "${driver_options[@]}")
echo "scaling.sh: ${command[*]}" >&2
nice "${command[@]}"
seconds=$(($(date +%s) - start))
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

csv=$out/scaling.csv
fits=$out/fits.csv
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mapfile -t series < <(tail -n +2 "$csv" | cut -d, -f1 | awk '!seen[$0]++')
for s in "${series[@]}"; do
  name=${s//\//_}
  awk -F, -v s="$s" '$1 == s && $6 != "" {print $3, $6}' "$csv" > "$tmp/$name.dat"  # CPU time
done
exponent() { awk -F, -v s="$1" '$1 == s {printf "%.2f", $5}' "$fits"; }  # of the CPU time
prefactor() { awk -F, -v s="$1" '$1 == s {print $6}' "$fits"; }
plot_lines() {  # plot_lines PREFIX...: data points and the fitted line of each series with a prefix
  local list=() s name i=1
  for s in "${series[@]}"; do
    for prefix in "$@"; do
      [[ $s == "$prefix"/* ]] || continue
      name=${s//\//_}
      [[ -s $tmp/$name.dat ]] || continue
      list+=("'$tmp/$name.dat' using 1:2 with points pt 7 ps 1.2 lc $i title '$s (p = $(exponent "$s"))'")
      list+=("$(prefactor "$s") * (x / 1000.0)**$(awk -F, -v s="$s" '$1 == s {print $5}' "$fits") with lines lc $i notitle")
      i=$((i + 1))
    done
  done
  local IFS=','
  echo "${list[*]}"
}
common="set terminal pngcairo size 1000,650 font ',11'
set grid
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set xlabel 'tets'
set ylabel 'median CPU time per step (ms)'
set key top left font ',10'
set xrange [500:300000]"
gnuplot <<GNUPLOT
$common
set output '$out/fem_step.png'
set title 'One backward Euler step against mesh size (E = 1e4, nu = 0.45, dt = 0.01 s); p: fitted exponent of CPU time'
plot $(plot_lines fem-step)
GNUPLOT
gnuplot <<GNUPLOT
$common
set output '$out/cut_step.png'
set title 'One cut step (cutter + local FEM update) at hand speed (1.67 mm per step); p: fitted exponent of CPU time'
plot $(plot_lines cut+update)
GNUPLOT

{
  echo "# Scaling: FEM step and cut step time against mesh size"
  echo
  echo "Made by \`benchmarks/experiments/scaling.sh${arguments:+ $arguments}\` on $(date -u '+%Y-%m-%d %H:%M UTC'), in ${seconds} s."
  echo "Driver command: \`${command[*]}\` (OPENBLAS_NUM_THREADS=$OPENBLAS_NUM_THREADS)."
  echo
  echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc --all) cores, load average (1, 5, 15 min)"
  echo "before: $load_before; after: $load_after (shared machine: a load above 2 inflates the times)."
  echo
  cat <<'TEXT'
Meshes: boxes of 10 x 5 x 5 cm cut into 2m x m x m cubes of six tets. Physics as issue 3's
benchmark (E = 1e4 Pa, nu = 0.45, rho = 1000, x = 0 face fixed, gravity, dt = 0.01 s, two assembly
threads; PCG tolerance 1e-6). FEM step: one linearised backward Euler step after an untimed one
(symbolic analysis and first preconditioner done), median of the timed steps. Cut step: a straight
blade through the whole height, in a tilted plane, advancing 1.67 mm per step (0.1 m/s at 60 Hz)
whatever the mesh size; cutter step + FemSystem::apply_topology_change, median over the steps after
the blade entered. p is the least-squares slope of log(time) on log(tets); the prefactor is the fitted
time at 1000 tets. At a fixed blade a cut step meets about (blade area / h^2) tets, i.e. it should
grow like tets^(2/3) if it follows the blade only, and like tets^1 if something scans the mesh.

TEXT
  echo "### Fitted exponents"
  echo
  echo "| series | p of CPU time | fitted CPU ms at 1k tets | p of wall time | fitted wall ms at 1k tets | points |"
  echo "|---|---|---|---|---|---|"
  tail -n +2 "$fits" | awk -F, '{printf "| %s | %.2f | %.3g | %.2f | %.3g | %s |\n", $1, $5, $6, $2, $3, $4}'
  echo
  echo "### Medians: CPU ms per step (wall ms in brackets)"
  echo
  header="| series |"; rule="|---|"
  mapfile -t sizes < <(tail -n +2 "$csv" | cut -d, -f3 | awk '!seen[$0]++')
  for n in "${sizes[@]}"; do header+=" $n tets |"; rule+="---|"; done
  echo "$header"; echo "$rule"
  for s in "${series[@]}"; do
    row="| $s |"
    for n in "${sizes[@]}"; do
      row+=" $(awk -F, -v s="$s" -v n="$n" '$1 == s && $3 == n {if ($5 == "") print "error"; else printf "%.3g (%.3g)", $6, $5}' "$csv") |"
    done
    echo "$row"
  done
  echo
  echo "Per step (linear iterations for the FEM step, tets added for the cut step):"
  echo
  echo "$header"; echo "$rule"
  for s in "${series[@]}"; do
    [[ $s == update/* ]] && continue
    row="| $s |"
    for n in "${sizes[@]}"; do
      row+=" $(awk -F, -v s="$s" -v n="$n" '$1 == s && $3 == n {printf "%.3g", $7}' "$csv") |"
    done
    echo "$row"
  done
  # the error is the 8th and last field and may hold commas
  errors=$(awk -F, 'NR > 1 {e = $0; for (i = 0; i < 7; ++i) e = substr(e, index(e, ",") + 1); if (e != "\"\"") print "- " $1 " at " $3 " tets: " e}' "$csv")
  if [[ -n $errors ]]; then echo; echo "Errors:"; echo; echo "$errors"; fi
  echo
  echo "![FEM step](fem_step.png)"
  echo
  echo "![cut step](cut_step.png)"
} > "$out/report.md"
echo "scaling.sh: wrote $out/report.md" >&2
