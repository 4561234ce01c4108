#!/usr/bin/env bash
# Solver stability per cutting variant (issue 5, item 2): runs solver_stability (the same cut of
# the kidney-like mesh per variant, then every solver over the (E, nu, dt) grid) and writes, under
# OUT (default benchmarks/results/solver-stability):
#   stability.csv, meshes.csv, summary.csv     the driver's results
#   stability.png                              critical step, PCG iterations, condition, stable cells
#   report.md                                  machine, command, the tables, how to read them
#   tables.md, run.txt                         its parts (--plot-only redraws from these files)
# Usage: benchmarks/experiments/solver_stability.sh [--build DIR] [--out DIR] [--full] [DRIVER OPTIONS]
#   --full: 500 steps per run (about 10x longer); --quick: the 8 corners of the grid, 20 steps
#   (a few minutes); other options go to the driver (see solver_stability --help). Default: the
#   27-cell grid, 50 steps: 20 minutes on the shared 2 cores at load 7-9.
# Needs gnuplot (scripts/install-deps.sh installs gnuplot-nox).
set -euo pipefail
arguments="$*"
cd "$(dirname "$0")/../.."
build=build
out=benchmarks/results/solver-stability
driver_options=()
plot_only=false
while (($#)); do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --plot-only) plot_only=true; shift ;;  # redraw and rewrite report.md from the last run's files
    *) driver_options+=("$1"); shift ;;
  esac
done
driver=$build/benchmarks/experiments/solver_stability
mkdir -p "$out"

# The systems are small (a few thousand dofs): OpenBLAS threads inside CHOLMOD would only spin
# against each other on a shared 2-core machine (measured: 3x slower), so one thread.
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1} OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
if ! $plot_only; then
  [[ -x $driver ]] || { echo "solver_stability.sh: $driver not built (cmake --build $build --target solver_stability)" >&2; exit 1; }
  load_before=$(cut -d' ' -f1-3 /proc/loadavg)
  start=$(date +%s)
  command=("$driver" --out "$out" "${driver_options[@]}")
  echo "solver_stability.sh: ${command[*]}" >&2
  nice "${command[@]}"
  seconds=$(($(date +%s) - start))
  # How this run was made, for report.md (and for --plot-only later).
  {
    echo "Made by \`benchmarks/experiments/solver_stability.sh${arguments:+ $arguments}\` on $(date -u '+%Y-%m-%d %H:%M UTC'), in ${seconds} s."
    echo "Driver command: \`${command[*]}\` (OPENBLAS_NUM_THREADS=$OPENBLAS_NUM_THREADS, OMP_NUM_THREADS=$OMP_NUM_THREADS)."
    echo
    echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc --all) cores, load average before: $load_before"
    echo "(shared machine: the step times in stability.csv are indicative only)."
  } > "$out/run.txt"
fi

# ---- plots: one file per variant with its rows, columns found by name ----
csv=$out/stability.csv
column() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
c_variant=$(column "$csv" variant); c_e=$(column "$csv" youngs_modulus); c_nu=$(column "$csv" poisson_ratio)
c_dt=$(column "$csv" dt); c_crit=$(column "$csv" critical_dt); c_cond=$(column "$csv" condition_estimate)
c_jacobi=$(column "$csv" be_pcg_jacobi_mean_iterations); c_ic=$(column "$csv" be_pcg_ic_mean_iterations)
c_jacobi_status=$(column "$csv" be_pcg_jacobi_status); c_ic_status=$(column "$csv" be_pcg_ic_status)
mapfile -t variants < <(tail -n +2 "$csv" | cut -d, -f"$c_variant" | awk '!seen[$0]++')
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for v in "${variants[@]}"; do
  # critical dt against E at nu = 0.49 (one row per E: dt does not change it)
  awk -F, -v v="$v" -v e="$c_e" -v nu="$c_nu" -v dt="$c_dt" -v c="$c_crit" \
    '$1 == v && $nu == 0.49 && $dt == 0.001 {print $e, $c}' "$csv" > "$tmp/$v.critical"
  # against dt at E = 1e5, nu = 0.49: condition estimate, PCG iterations (NaN when not converged)
  awk -F, -v v="$v" -v e="$c_e" -v nu="$c_nu" -v dt="$c_dt" -v cond="$c_cond" -v j="$c_jacobi" -v ic="$c_ic" \
      -v js="$c_jacobi_status" -v is="$c_ic_status" \
    '$1 == v && $e == 100000 && $nu == 0.49 {print $dt, $cond, ($js == "ok" ? $j : "NaN"), ($is == "ok" ? $ic : "NaN")}' \
    "$csv" > "$tmp/$v.by_dt"
done
lines() {  # lines SUFFIX USING
  local list=() v
  for v in "${variants[@]}"; do list+=("'$tmp/$v.$1' using $2 with linespoints lw 2 title '$v'"); done
  local IFS=','
  echo "${list[*]}"
}
gnuplot <<GNUPLOT
set terminal pngcairo size 1400,1000 font ',11'
set output '$out/stability.png'
set multiplot layout 2,2 title 'Solver stability after the same cut of the kidney-like mesh (gravity, both poles held, no damping)'
set grid
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set key top right font ',9'
set title 'explicit critical step 2/sqrt({/Symbol l}_{max}(M^{-1}K)), nu = 0.49 (dashed: the grid dt)'
set yrange [1e-8:3e-2]
set xlabel 'Young modulus E (Pa)'
set ylabel 'critical dt (s)'
set arrow from graph 0, first 1e-4 to graph 1, first 1e-4 nohead dt 2 lc 'gray'
set arrow from graph 0, first 1e-3 to graph 1, first 1e-3 nohead dt 2 lc 'gray'
set arrow from graph 0, first 1e-2 to graph 1, first 1e-2 nohead dt 2 lc 'gray'
plot $(lines critical 1:2)
unset arrow
set autoscale y
set title 'backward Euler + pcg-jacobi to 1e-8: iterations per step (E = 1e5, nu = 0.49)'
set xlabel 'dt (s)'
set xrange [5e-5:2e-2]
set ylabel 'mean iterations'
set key top left
plot $(lines by_dt 1:3)
set title 'backward Euler + pcg-ic to 1e-8: iterations per step (E = 1e5, nu = 0.49)'
plot $(lines by_dt 1:4)
set title 'CHOLMOD condition estimate 1/rcond of M + h^2 K (E = 1e5, nu = 0.49)'
set ylabel '1 / rcond'
plot $(lines by_dt 1:2)
unset multiplot
GNUPLOT

summary=$out/summary.csv
gnuplot <<GNUPLOT
set terminal pngcairo size 1000,500 font ',11'
set output '$out/stable_cells.png'
set datafile separator ','
set title "Where each solver stays stable: cells of the (E, nu, dt) grid, per cutting variant"
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set boxwidth 0.9
set ylabel 'stable cells'
set yrange [0:*]
set grid ytics
set key outside right
set xtics rotate by -20
plot '$summary' skip 1 using 3:xtic(1) title 'BE + CHOLMOD', '' skip 1 using 4 title 'BE + pcg-jacobi', \
     '' skip 1 using 5 title 'BE + pcg-ic', '' skip 1 using 6 title 'symplectic Euler'
GNUPLOT

{
  echo "# Solver stability per cutting variant after the same cut"
  echo
  cat "$out/run.txt"
  echo
  cat <<'TEXT'
Setup: the scene `scenes/kidney-hybrid-cut.json`: its mesh and its blade, cut on the rest shape by
each variant exactly as `softcut run` steps it (the scene's dt and keyframes, then withdraw);
`uncut` is the reference. The cut goes through the whole organ, so both end caps (9 % of the
long axis at each pole) are held and each half hangs from its own pole. Runs start at rest under
gravity, without damping, at the scene's density with the grid's E and nu. Energy drift is
relative to the motion's energy (max of kinetic + elastic over the backward Euler run of the same
cell), because the total includes gravity and its own value depends on the origin.

How to read it: the explicit critical step falls with the smallest, thinnest tet the cut leaves
(lambda_max grows like 1 / (h_min^2) times the wave speed squared), so it tells at a glance which
variant an explicit integrator survives; the PCG iteration counts follow the conditioning of
M + h^2 K (growing with h^2 lambda_max); backward Euler with a direct solver is the solver that
should survive everything, and its drift is its numerical dissipation.

TEXT
  cat "$out/tables.md"
  echo
  echo "![stability](stability.png)"
  echo
  echo "![stable cells](stable_cells.png)"
} > "$out/report.md"
echo "solver_stability.sh: wrote $out/report.md" >&2
