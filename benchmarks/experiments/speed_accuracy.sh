#!/usr/bin/env bash
# Speed against accuracy (issue 5, item 3): runs speed_accuracy (the kidney cut scene with one knob
# changed at a time: integrator, linear solver and tolerance, dt, cutting variant, snap threshold,
# mesh resolution) and writes, under OUT (default benchmarks/results/speed-accuracy):
#   speed_accuracy.csv      one row per run: ms per step, errors against the two references
#                           (same mesh; finest mesh), Pareto flags, the cutter's cost, lag, growth
#   pareto.png              time per step against error, the Pareto fronts drawn
#   cutter.png              the cutter's cost per cutting step against lag and element growth
#   report.md               machine, command, the tables (findings.md, if present, is written by
#                           hand and goes into report.md as it is)
#   tables.md, run.txt, *.dat  its parts (--plot-only redraws and rewrites report.md from them)
# Usage: benchmarks/experiments/speed_accuracy.sh [--build DIR] [--out DIR] [--full]
#                                                 [--mesh-scales S,...] [DRIVER OPTIONS]
#   Default: the first 0.4 s of the scene (the blade is half way through), without sundials-arkode;
#   --full: the whole scene and sundials-arkode too (its adaptive steps take many minutes).
#   Mesh resolution: gmsh meshes scenes/meshes/kidney.geo (the source of the scene's kidney.msh,
#   which is its -clscale 1) at each -clscale of --mesh-scales (default 1.6,0.7,0.55: about 1k,
#   10k and 19k tets) into a temporary folder; the finest is the reference mesh. Without gmsh the
#   mesh knob and the finest-mesh error are left out (the report says so). --mesh-scales none: the
#   same without trying.
#   Needs gnuplot; gmsh for the mesh knob (scripts/install-deps.sh installs both).
set -euo pipefail
arguments="$*"
cd "$(dirname "$0")/../.."
build=build
out=benchmarks/results/speed-accuracy
duration=(--duration 0.4)
span="the first 0.4 s"
mesh_scales=1.6,0.7,0.55
driver_options=()
plot_only=false
while (($#)); do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --plot-only) plot_only=true; shift ;;  # redraw and rewrite report.md from the last run's files
    --out) out=$2; shift 2 ;;
    --full) duration=(--integrators backward-euler-newton,sundials-arkode,symplectic-euler,central-difference)
            span="the whole scene"; shift ;;
    --mesh-scales) mesh_scales=$2; shift 2 ;;
    --duration) duration=(--duration "$2"); span="the first $2 s"; shift 2 ;;
    *) driver_options+=("$1"); shift ;;
  esac
done
driver=$build/benchmarks/experiments/speed_accuracy
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

if ! $plot_only; then
[[ -x $driver ]] || { echo "speed_accuracy.sh: $driver not built (cmake --build $build --target speed_accuracy)" >&2; exit 1; }

# The other resolutions of the kidney, meshed by gmsh from the scene mesh's source (one thread and
# the .geo's fixed seed: the same mesh every time; -clscale 1 gives the shipped kidney.msh).
mesh_note="Mesh resolution: not swept (--mesh-scales none)."
if [[ $mesh_scales != none ]]; then
  if command -v gmsh > /dev/null; then
    mesh_files=()
    IFS=',' read -ra scales <<< "$mesh_scales"
    for scale in "${scales[@]}"; do
      file=$tmp/kidney-clscale-$scale.msh
      gmsh -3 -nt 1 -clscale "$scale" -format msh41 -o "$file" scenes/meshes/kidney.geo > "$tmp/gmsh-$scale.log" 2>&1 ||
        { echo "speed_accuracy.sh: gmsh failed for -clscale $scale:" >&2; tail -5 "$tmp/gmsh-$scale.log" >&2; exit 1; }
      mesh_files+=("$file")
    done
    driver_options+=(--meshes "$(IFS=','; echo "${mesh_files[*]}")")
    mesh_note="Meshes: \`gmsh -3 -nt 1 -clscale S -format msh41 scenes/meshes/kidney.geo\` for S in $mesh_scales ($(gmsh --version 2>&1 | tail -1))."
  else
    echo "speed_accuracy.sh: gmsh not found: the mesh resolution knob is left out" >&2
    mesh_note="Mesh resolution: not swept (gmsh was not installed on this machine)."
  fi
fi

# Small systems: OpenBLAS / OpenMP threads inside CHOLMOD only spin on a shared 2-core machine.
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1} OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
start=$(date +%s)
command=("$driver" --out "$out" "${duration[@]}" "${driver_options[@]}")
echo "speed_accuracy.sh: ${command[*]}" >&2
nice "${command[@]}"
seconds=$(($(date +%s) - start))
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
# The command as it can be retyped: the temporary mesh folder named as such.
shown_command="${command[*]}"
shown_command=${shown_command//$tmp/MESHES}
# How this run was made, for report.md (and for --plot-only later; the first line, a comment,
# keeps the plots' title).
{
  echo "<!-- span: $span -->"
  echo "Made by \`benchmarks/experiments/speed_accuracy.sh${arguments:+ $arguments}\` on $(date -u '+%Y-%m-%d %H:%M UTC'), in ${seconds} s."
  echo "Driver command: \`$shown_command\` (OPENBLAS_NUM_THREADS=$OPENBLAS_NUM_THREADS, OMP_NUM_THREADS=$OMP_NUM_THREADS; MESHES: the script's temporary folder)."
  echo "$mesh_note"
  echo
  echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc --all) cores, load average (1, 5, 15 min)"
  echo "before: $load_before; after: $load_after (shared machine: a load above 2 inflates the wall times; CPU times less so)."
} > "$out/run.txt"
fi
span=$(sed -n '1s/^<!-- span: \(.*\) -->$/\1/p' "$out/run.txt")

# ---- pareto.png: left the same-mesh error (the knob's own), right the error vs the finest mesh ----
dat=$out/speed_accuracy.dat
mapfile -t knobs < <(sed -n 's/^# //p' "$dat")
has_finest=false
[[ -s $out/pareto_front_finest.dat ]] && has_finest=true
points() {  # points ERROR_COLUMN PARETO_COLUMN finest|same
  local plots=() i label
  for i in "${!knobs[@]}"; do
    [[ $3 == same && ${knobs[$i]} == mesh ]] && continue
    plots+=("'$dat' index $i using 1:$1 with points pt 7 ps 1.5 lc $((i + 1)) title '${knobs[$i]}'")
    # Solver, variant and snap runs crowd together: label only their Pareto points (on the right,
    # the baseline sits on the scene's mesh row: its label would cover that one).
    label=3
    [[ ${knobs[$i]} == solver || ${knobs[$i]} == variant || ${knobs[$i]} == snap ]] && label="(\$$2 == 1 ? stringcolumn(3) : \"\")"
    [[ $3 == finest && ${knobs[$i]} == baseline ]] && label='("")'
    plots+=("'$dat' index $i using 1:$1:$label with labels offset 0.8,0.6 left font ',8' tc lt $((i + 1)) notitle")
  done
  local IFS=','
  echo "${plots[*]}"
}
front_same="'$out/pareto_front.dat' using 1:2 with steps lw 1.5 dt 2 lc 'black' title 'Pareto front'"
front_finest="'$out/pareto_front_finest.dat' using 1:2 with steps lw 1.5 dt 2 lc 'black' title 'Pareto front'"
if $has_finest; then
  layout="set terminal pngcairo size 2000,850 font ',11'
set output '$out/pareto.png'
set multiplot layout 1,2 title 'Speed against accuracy, one knob at a time (kidney cut scene, $span)'"
else
  layout="set terminal pngcairo size 1200,850 font ',11'
set output '$out/pareto.png'
set multiplot layout 1,1 title 'Speed against accuracy, one knob at a time (kidney cut scene, $span)'"
fi
gnuplot <<GNUPLOT
$layout
set grid
set logscale xy
set format y '10^{%L}'
set xlabel 'mean CPU time per step (ms, one thread)'
set ylabel 'RMS position error / RMS displacement at the end'
set key top right font ',10'
set title "error vs the same-mesh reference (scene's mesh, dt/4, CHOLMOD)"
plot $(points 2 4 same), $front_same
$(if $has_finest; then echo "set title \"error vs the finest-mesh reference (finest mesh, dt/4, CHOLMOD): all knobs\"
plot $(points 5 6 finest), $front_finest"; fi)
unset multiplot
GNUPLOT

# ---- cutter.png: cost per cutting step against lag (surface, core) and against element growth ----
cutter=$out/cutter.dat
# One point per run (cutter.dat: one line each), its own colour and point type, named in the key.
palette=('#1f77b4' '#ff7f0e' '#2ca02c' '#d62728' '#9467bd' '#8c564b' '#e377c2' '#7f7f7f' '#bcbd22' '#17becf'
         '#000000' '#aec7e8' '#ffbb78' '#98df8a' '#c5b0d5' '#c49c94')
mapfile -t cutter_labels < <(grep -v '^#' "$cutter" | sed -n 's/^[^"]*"\(.*\)"$/\1/p')
cutter_plot() {  # cutter_plot COLUMN KEY(title|notitle)
  local list=() i title
  for i in "${!cutter_labels[@]}"; do
    title="title \"${cutter_labels[$i]}\""
    [[ $2 == notitle ]] && title=notitle
    list+=("'$cutter' every ::$i::$i using 1:$1 with points pt $((i % 14 + 1)) ps 2 lw 2 lc rgb '${palette[$((i % ${#palette[@]}))]}' $title")
  done
  # A panel whose column has no value at all (say, no lag in the core within a short run): gnuplot
  # refuses to plot only undefined points, so draw a point far outside the range instead.
  awk -v c="$1" '!/^#/ && $c != "NaN" {found = 1} END {exit !found}' "$cutter" ||
    list=("'+' using (1):(1e9) with points notitle")
  local IFS=','
  echo "${list[*]}"
}
# Both lag panels on one scale, from 0 to above the largest lag (1 mm when there is none).
lag_top=$(awk '!/^#/ {for (c = 2; c <= 3; ++c) if ($c != "NaN" && $c > top) top = $c} END {print (top > 0 ? top * 1.15 : 1)}' "$cutter")
# (a run too short for the blade to reach the tissue has no cutting step: nothing to draw)
cutter_image=false
if awk '!/^#/ && $1 != "NaN" {found = 1} END {exit !found}' "$cutter"; then
cutter_image=true
gnuplot <<GNUPLOT
set terminal pngcairo size 2200,750 font ',11'
set output '$out/cutter.png'
set multiplot title 'The cutter over the whole cut: median wall time of cut + FEM update per cutting step, against the incision lag and the element growth'
set grid
set logscale x
set xlabel 'cut + FEM update per cutting step (ms, wall, median)'
set size 0.27, 0.92
set origin 0.0, 0.0
set title 'lag at the surface, mean over the steps in the tissue'
set ylabel 'lag (mm)'
set yrange [-0.2:$lag_top]
plot $(cutter_plot 2 notitle)
set origin 0.27, 0.0
set title 'lag in the core, mean over the steps in the tissue'
plot $(cutter_plot 3 notitle)
set size 0.46, 0.92
set origin 0.54, 0.0
set rmargin 44
set key outside right top font ',10'
set title 'element growth: most tets during the run / tets before'
set ylabel 'most tets / before'
set autoscale y
plot $(cutter_plot 4 title)
unset multiplot
GNUPLOT
fi

{
  echo "# Speed against accuracy, one knob at a time"
  echo
  tail -n +2 "$out/run.txt"
  echo
  cat <<'TEXT'
The scene `scenes/kidney-hybrid-cut.json` as shipped (hybrid with 15 % snapping), run with one
setting changed from a base of backward Euler + CHOLMOD at the scene's dt. Knobs: integrator,
linear solver and tolerance, dt, cutting variant (the variants that do not snap, without
snapping), snap threshold (every variant that snaps, at 0, 5, 15 and 30 % of the edge length), mesh
resolution (the kidney meshed coarser and finer by gmsh from the same .geo; at the base settings).

Two references, both backward Euler + CHOLMOD (a direct solve) at dt / 4: the **same-mesh
reference** on the scene's mesh, and the **finest-mesh reference** on the finest mesh (the issue's
reference: fine dt, direct solver, finest mesh). Error: RMS over fixed sample points, the rest
positions of the scene mesh's original nodes, of |x - x_ref| at the end, over the RMS reference
displacement |x_ref - X|. On the scene's mesh x is the node's own position (orphaned nodes skipped);
on another mesh it is that run's piecewise-linear FEM field at the point, found by barycentric
lookup in the tet whose rest shape contains it (for a point just outside the other mesh's
facets: the tet it is least outside of). Why points and not one scalar such as the tip
displacement: a scalar can cancel errors of opposite sign elsewhere, and the same points serve
both errors, so the columns read alike. The error against the finest mesh adds the scene mesh's
discretisation error to every knob's own, so on the right-hand plot most knobs sit on that floor;
the same-mesh error shows what the knob itself costs. Variants and snap thresholds are compared
against the reference's cut (hybrid, 15 %), so their "error" is mostly the difference of the cut
itself, not a numerical error; near the incision the mesh rows compare their own cuts too.

The cutter table and plot come from a second run of each variant, snap and mesh row over the
scene's whole duration (0.75 s: the blade leaves the organ at about 0.71 s), because within the
first 0.4 s the blade has not yet reached the core of the scene's mesh (`--cutter-duration`).

Time: mean CPU time of a whole step (cut + FEM update + solve; one thread, so CPU time is the
work, which other jobs on the shared machine inflate far less than wall time), its wall time, and
the wall time of the cut + update part. Pareto (on CPU time): no other run is both at least as
fast and at least as accurate, per error column.

TEXT
  if [[ -s $out/findings.md ]]; then
    cat "$out/findings.md"
    echo
  fi
  cat "$out/tables.md"
  echo
  echo "![Pareto](pareto.png)"
  echo
  if $cutter_image; then
    echo "![The cutter: cost against lag and growth, over the whole cut](cutter.png)"
  else
    echo "(No cutter plot: the blade did not cut within the run.)"
  fi
} > "$out/report.md"
echo "speed_accuracy.sh: wrote $out/report.md" >&2
