#!/usr/bin/env bash
# Solver stability per cutting variant (issue 5, item 2): runs solver_stability (the same cut of
# the kidney-like mesh per variant, then every solver over the (E, nu, dt) grid) and writes, under
# OUT (default benchmarks/results/solver-stability):
#   stability.csv, meshes.csv, summary.csv     the driver's results
#   stability_map.dat                          per variant and cell, stable or not per solver
#   stability.png                              critical step, PCG iterations, condition
#   stability_map.png, stable_cells.png        which variant keeps which solver stable where
#   report.md                                  machine, command, the tables, how to read them
#   tables.md, run.txt                         its parts (--plot-only redraws from these files;
#                                              findings.md, if present, is written by hand and
#                                              goes into report.md as it is)
# Usage: benchmarks/experiments/solver_stability.sh [--build DIR] [--out DIR] [--full] [DRIVER OPTIONS]
#   Variants: uncut, every cutter variant, those that snap (all but the baselines) also with 5 % and 15 % snapping
#   ("mes:0.15"; --variants picks others). --full: 500 steps per run (about 10x longer); --quick:
#   the 8 corners of the grid, 20 steps; --youngs-moduli / --poisson-ratios / --time-steps
#   replace an axis of the grid; other options go to the driver (see solver_stability --help).
#   Default: the 27-cell grid, 50 steps, 10 variants (3 of them share a mesh: run once).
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
# The panels hold one or two grid axes at a grid value; they take the run's own middle value of
# each axis (the lower of two), so any grid (--quick's corners, a --time-steps subset) plots.
csv=$out/stability.csv
column() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
c_variant=$(column "$csv" variant); c_e=$(column "$csv" youngs_modulus); c_nu=$(column "$csv" poisson_ratio)
c_dt=$(column "$csv" dt); c_crit=$(column "$csv" critical_dt); c_cond=$(column "$csv" condition_estimate)
c_jacobi=$(column "$csv" be_pcg_jacobi_mean_iterations); c_ic=$(column "$csv" be_pcg_ic_mean_iterations)
c_jacobi_status=$(column "$csv" be_pcg_jacobi_status); c_ic_status=$(column "$csv" be_pcg_ic_status)
grid_values() { tail -n +2 "$csv" | cut -d, -f"$1" | sort -gu; }
middle_value() { local v; mapfile -t v < <(grid_values "$1"); echo "${v[$(((${#v[@]} - 1) / 2))]}"; }
e_mid=$(middle_value "$c_e"); nu_mid=$(middle_value "$c_nu"); dt_mid=$(middle_value "$c_dt")
mapfile -t grid_dts < <(grid_values "$c_dt")
dt_min=${grid_dts[0]}; dt_max=${grid_dts[-1]}
mapfile -t variants < <(tail -n +2 "$csv" | cut -d, -f"$c_variant" | awk '!seen[$0]++')
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for v in "${variants[@]}"; do
  # critical dt against E at the middle nu (one row per E: dt does not change it)
  awk -F, -v v="$v" -v e="$c_e" -v nu="$c_nu" -v dt="$c_dt" -v c="$c_crit" -v nu_mid="$nu_mid" -v dt_mid="$dt_mid" \
    '$1 == v && $nu == nu_mid && $dt == dt_mid {print $e, $c}' "$csv" > "$tmp/$v.critical"
  # against dt at the middle E and nu: condition estimate, PCG iterations (NaN when not converged)
  awk -F, -v v="$v" -v e="$c_e" -v nu="$c_nu" -v cond="$c_cond" -v j="$c_jacobi" -v ic="$c_ic" \
      -v js="$c_jacobi_status" -v is="$c_ic_status" -v e_mid="$e_mid" -v nu_mid="$nu_mid" -v dt="$c_dt" \
    '$1 == v && $e == e_mid && $nu == nu_mid {print $dt, $cond, ($js == "ok" ? $j : "NaN"), ($is == "ok" ? $ic : "NaN")}' \
    "$csv" > "$tmp/$v.by_dt"
done
# One colour and point type per variant (gnuplot's default 8 colours would repeat past 8 variants).
palette=('#1f77b4' '#ff7f0e' '#2ca02c' '#d62728' '#9467bd' '#8c564b' '#e377c2' '#7f7f7f' '#bcbd22' '#17becf'
         '#000000' '#aec7e8' '#ffbb78' '#98df8a')
lines() {  # lines SUFFIX USING
  local list=() i v
  for i in "${!variants[@]}"; do
    v=${variants[$i]}
    list+=("'$tmp/$v.$1' using $2 with linespoints lw 2 pt $((i % 13 + 1)) lc rgb '${palette[$((i % ${#palette[@]}))]}' title '$v'")
  done
  local IFS=','
  echo "${list[*]}"
}
dt_arrows=""
for dt in "${grid_dts[@]}"; do
  dt_arrows+="set arrow from graph 0, first $dt to graph 1, first $dt nohead dt 2 lc 'gray'"$'\n'
done
gnuplot <<GNUPLOT
set terminal pngcairo size 1400,1000 font ',11'
set output '$out/stability.png'
set multiplot layout 2,2 title 'Solver stability after the same cut of the kidney-like mesh (gravity, both poles held, no damping)'
set grid
set logscale xy
set format x '10^{%L}'
set format y '10^{%L}'
set key top right font ',9'
set title 'explicit critical step 2/sqrt({/Symbol l}_{max}(M^{-1}K)), nu = $nu_mid (dashed: the grid dt)'
set yrange [1e-8:3e-2]
set xlabel 'Young modulus E (Pa)'
set ylabel 'critical dt (s)'
$dt_arrows
plot $(lines critical 1:2)
unset arrow
set autoscale y
set title 'backward Euler + pcg-jacobi to 1e-8: iterations per step (E = $e_mid, nu = $nu_mid)'
set xlabel 'dt (s)'
set xrange [$dt_min / 2.0 : $dt_max * 2.0]
set ylabel 'mean iterations'
set key top left
plot $(lines by_dt 1:3)
set title 'backward Euler + pcg-ic to 1e-8: iterations per step (E = $e_mid, nu = $nu_mid)'
plot $(lines by_dt 1:4)
set title 'CHOLMOD condition estimate 1/rcond of M + h^2 K (E = $e_mid, nu = $nu_mid)'
set ylabel '1 / rcond'
plot $(lines by_dt 1:2)
unset multiplot
GNUPLOT

# The stability map: per solver, a grid of variants (rows) by (E, nu, dt) cells (columns), green
# where the solver stayed stable, red where it did not (stability_map.dat, the driver's verdicts).
map=$out/stability_map.dat
n_variants=${#variants[@]}
n_cells=$(awk '!/^#/ {print $2}' "$map" | sort -nu | wc -l)
# Pixel layout: each panel a title and one 24 px row per variant; the cell labels (rotated) under
# the last panel only, all panels sharing the columns.
row_px=24; title_px=34; label_px=190; head_px=40
panel_px=$((n_variants * row_px + title_px))
height=$((head_px + 4 * panel_px + label_px))
gnuplot <<GNUPLOT
set terminal pngcairo size $((n_cells * 42 + 440)),$height font ',10'
set output '$out/stability_map.png'
set multiplot title 'Which variant keeps which solver stable where (green: stable, red: failed)'
set xrange [-0.5:$n_cells - 0.5]
set yrange [$n_variants - 0.5:-0.5]
set xtics rotate by 90 right font ',9' scale 0
set ytics font ',10' scale 0
set key outside right top
set style fill solid 0.9 noborder
set lmargin at screen 230.0 / $((n_cells * 42 + 440))
set rmargin at screen 1.0 - 170.0 / $((n_cells * 42 + 440))
colour(ok) = ok > 0.5 ? 0x2ca02c : 0xd62728
names = "'backward Euler + CHOLMOD: no failure, no energy growth' \
         'backward Euler + pcg-jacobi: converged to 1e-8 at every step' \
         'backward Euler + pcg-ic: converged to 1e-8 at every step' \
         'symplectic Euler: finite, energy error below the energy of the motion'"
do for [i = 0:3] {
  top = 1.0 - ($head_px + i * $panel_px + $title_px) / ($height + 0.0)
  set tmargin at screen top
  set bmargin at screen top - $n_variants * $row_px / ($height + 0.0)
  set title word(names, i + 1) offset 0, -0.3
  if (i == 0) {
    set key
  } else {
    unset key
  }
  if (i < 3) {
    unset xtics
    plot '$map' using 2:1:(0.47):(0.44):(colour(column(5 + i))):ytic(3) with boxxyerror lc rgb variable notitle, \
         keyentry with boxes lc rgb 0x2ca02c title 'stable', keyentry with boxes lc rgb 0xd62728 title 'failed'
  } else {
    set xtics rotate by 90 right font ',9' scale 0
    plot '$map' using 2:1:(0.47):(0.44):(colour(column(5 + i))):xtic(4):ytic(3) with boxxyerror lc rgb variable notitle, \
         keyentry with boxes lc rgb 0x2ca02c title 'stable', keyentry with boxes lc rgb 0xd62728 title 'failed'
  }
}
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
`uncut` is the reference; `mes:0.15` is mes with 15 % snapping (the threshold as a fraction of
the edge length). Variants whose cut leaves the very same mesh as an earlier one (column "same
mesh as") share its results: the runs are deterministic, they would repeat the same numbers. The cut goes through the whole organ, so both end caps (9 % of the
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
  if [[ -s $out/findings.md ]]; then
    cat "$out/findings.md"
    echo
  fi
  echo "![Which variant keeps which solver stable where](stability_map.png)"
  echo
  cat "$out/tables.md"
  echo
  echo "The same verdicts counted per variant:"
  echo
  echo "![stable cells](stable_cells.png)"
  echo
  echo "Critical step against E, and against dt the PCG iterations and CHOLMOD's condition estimate (at"
  echo "the grid's middle values, named in the titles):"
  echo
  echo "![stability](stability.png)"
} > "$out/report.md"
echo "solver_stability.sh: wrote $out/report.md" >&2
