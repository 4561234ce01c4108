#!/usr/bin/env bash
# Paper reproduction (Zhang et al. 2009, Figs. 7-10 and 12): one scalpel cut through the kidney-like
# mesh and through two real meshes (SOFA's liver2, the IPC bunny) with every cutter variant, through
# `softcut run` and `softcut render` as a user would run them. Writes, under OUT (default
# benchmarks/results/paper-figures):
#   <mesh>/<variant>/metrics.csv, summary.json   the runs (frames deleted)
#   <mesh>/element_growth.png, avgd.png, qar.png, temporary_operations.png, lag_surface.png, lag_core.png
#   <mesh>/surface_mid_cut.png, volume_mid_cut.png   contact sheets of the mid-cut renders (Fig. 12)
#   report.md                                      the tables beside the paper's figures
# Usage: benchmarks/paper/paper_figures.sh [--out DIR] [--softcut PATH] [--mesh kidney|liver2|bunny]...
#   --mesh (repeatable) runs only the named meshes; the default is all three.
# The real meshes are read from $SOFTCUT_EXTERNAL_DATA (default ../shared/data beside the checkout).
# Needs gnuplot (scripts/install-deps.sh installs gnuplot-nox). Takes 7 to 11 minutes on 2 shared cores,
# most of it the bunny (19k tets, about 30 s a run).
set -euo pipefail
cd "$(dirname "$0")/../.."
command_line="benchmarks/paper/paper_figures.sh $*"
out=benchmarks/results/paper-figures
softcut=./build/softcut
selected=()
while (($#)); do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --softcut) softcut=$2; shift 2 ;;
    --mesh) selected+=("$2"); shift 2 ;;
    *) echo "paper_figures.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
# CHOLMOD runs on OpenBLAS; its threads spin against each other on a shared 2-core machine.
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
started=$SECONDS
load_at_start=$(cut -d' ' -f1-3 /proc/loadavg)

data=${SOFTCUT_EXTERNAL_DATA:-../shared/data}
# The scene files name their mesh relative to themselves; a relative override would be read
# relative to scenes/, so the data folder is made absolute before it is passed through --set.
data_dir() {
  [[ -d $data ]] || { echo "paper_figures.sh: no data folder $data (set SOFTCUT_EXTERNAL_DATA)" >&2; exit 2; }
  (cd "$data" && pwd)
}

# One row per mesh: name, scene, mesh file under the data folder ('-' = the scene's own file),
# cut plane x (the blade sweeps the plane x = const along +y), mid-cut time (the blade at the middle
# of the organ's section in that plane, from the rest mesh's nodes within a few mm of the plane),
# the time the blade enters and leaves the organ, a camera for the surface view.
mesh_table=(
  "kidney scenes/kidney-hybrid-cut.json - 0.0101 0.50 0.29 0.71 40,20"
  "liver2 scenes/paper-liver2-cut.json sofa/liver2.msh -0.0133 0.65 0.28 1.03 40,20"
  "bunny scenes/paper-bunny-cut.json ipc/bunny.msh -0.0100 0.52 0.18 0.87 40,20"
)
# Runs as variant[:snap threshold]; each writes to a folder named after it (hybrid-snap5, ...).
runs=(progressive-ss progressive-ss-shortcut hybrid hybrid:0.05 hybrid:0.15 mes mes:0.05 mes:0.15
      element-deletion)
# The variants rendered mid-cut (Fig. 12 shows non-progressive, progressive and hybrid).
rendered=(progressive-ss hybrid hybrid-snap15 mes mes-snap15 element-deletion)
mkdir -p "$out"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

run_name() {  # run_name RUN: hybrid:0.15 -> hybrid-snap15
  local run=$1
  if [[ $run == *:* ]]; then
    echo "${run%%:*}-snap$(awk -v s="${run#*:}" 'BEGIN{printf "%d", 100*s + 0.5}')"
  else
    echo "$run"
  fi
}
is_rendered() { local v; for v in "${rendered[@]}"; do [[ $v == "$1" ]] && return 0; done; return 1; }
# Column numbers by header name, so the plots follow metrics.csv if its columns move.
column() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
# The frame file of scene.pvd nearest to a time.
frame_at() {  # frame_at PVD TIME
  awk -v t="$2" 'match($0, /timestep="[^"]*"/) {
      ts = substr($0, RSTART + 10, RLENGTH - 11); match($0, /file="[^"]*"/); f = substr($0, RSTART + 6, RLENGTH - 7)
      d = ts - t; if (d < 0) d = -d; if (best == "" || d < bestd) {best = f; bestd = d} }
    END{print best}' "$1"
}

# One colour per variant, and lines thinner for each later variant, so that variants whose curves
# are the same (the progressive ones often are) show as a thin line inside a thicker one.
colours=('#9400d3' '#009e73' '#56b4e9' '#e69f00' '#c8b400' '#0072b2' '#e51e10' '#000000' '#a0a0a0')
style() {  # style INDEX: gnuplot line style of the INDEX-th variant
  awk -v i="$1" -v c="${colours[$1]}" 'BEGIN{printf "lw %.1f lc rgb \"%s\"", 4.5 - 0.4 * i, c}'
}
plot() {  # plot DIR FILE TITLE YLABEL XLABEL USING [EXTRA gnuplot commands]
  local dir=$1 file=$2 title=$3 ylabel=$4 xlabel=$5 using=$6 extra=${7:-} lines=() i
  for i in "${!variants[@]}"; do
    lines+=("'$dir/${variants[i]}/metrics.csv' using $using with lines $(style "$i") title '${variants[i]}'")
  done
  local IFS=','
  gnuplot <<GNUPLOT
set terminal pngcairo size 900,500
set output '$dir/$file'
set datafile separator ','
set key outside right
set grid
set title '$title'
set xlabel '$xlabel'
set ylabel '$ylabel'
$extra
plot ${lines[*]}
GNUPLOT
}

contact_sheet() {  # contact_sheet OUT.png WIDTH HEIGHT TILE.png... : WIDTH x HEIGHT tiles, three a row,
  local sheet=$1 width=$2 height=$3; shift 3  # shrunk to 320 pixels wide, labelled with the tile's name
  local rows=$(( ($# + 2) / 3 )) cell_height=$((320 * height / width)) tile label
  {
    echo "set terminal pngcairo size 960,$((cell_height * rows))"
    echo "set output '$sheet'"
    echo "set multiplot layout $rows,3 margins 0,1,0,1 spacing 0,0"
    echo "unset border; unset tics; unset key; set xrange [0:$width]; set yrange [0:$height]; set size ratio -1"
    for tile in "$@"; do
      label=$(basename "$tile" .png); label=${label#*-}
      echo "set label 1 '$label' at graph 0.03, graph 0.08 front font ',11'"
      echo "plot '$tile' binary filetype=png with rgbimage"
    done
    echo "unset multiplot"
  } | gnuplot
}

# ---- one mesh: the runs, the plots, the renders, its part of the report ----
cut_mesh() {
  local mesh=$1 scene=$2 file=$3 cut_x=$4 mid=$5 enter=$6 leave=$7 view=$8
  local dir="$out/$mesh" mesh_set=() run variant snap name
  mkdir -p "$dir" "$scratch/$mesh"
  local mesh_file dt mid_step
  if [[ $file != - ]]; then
    mesh_file=$(data_dir)/$file
    [[ -f $mesh_file ]] || { echo "paper_figures.sh: no mesh file $mesh_file" >&2; exit 2; }
    mesh_set=(--set "mesh.file=$mesh_file")
  fi
  dt=$("$softcut" validate "$scene" "${mesh_set[@]}" | awk '/^  time/{print $5}')
  mid_step=$(awk -v t="$mid" -v dt="$dt" 'BEGIN{printf "%d", t / dt + 0.5}')
  variants=()
  for run in "${runs[@]}"; do
    variant=${run%%:*}
    snap=0
    [[ $run == *:* ]] && snap=${run#*:}
    name=$(run_name "$run")
    variants+=("$name")
    echo "paper_figures: $mesh $name" >&2
    local frames=(--set output.frames=false)
    # A rendered run keeps a frame every mid_step steps, so the mid-cut state is one of them.
    # Its own picture of each frame (output.pictures = frames) is the surface view: softcut render
    # reads a frame back as a mesh file and refuses one with inverted tets, which the sagging
    # organs have (metrics.csv, inverted).
    is_rendered "$name" && frames=(--set output.frames=true --set output.frames_every="$mid_step"
                                   --set output.pictures=frames --set "output.picture_view=[$view]")
    "$softcut" run "$scene" --out "$dir/$name" --quiet "${mesh_set[@]}" \
      --set cutter.variant="$variant" --set cutter.snap_threshold="$snap" --set output.pictures=none "${frames[@]}"
    if is_rendered "$name"; then
      local frame
      frame=$(frame_at "$dir/$name/scene.pvd" "$mid")
      cp "$dir/$name/${frame%.vtu}.png" "$scratch/$mesh/surface-$name.png"
      # The volume view needs the mid-cut mesh at rest: the organ sags by centimetres, which moves
      # the cut surface off any plane. The cut is made on the rest shape (cutter.shape = rest), so
      # the same run without gravity, stopped at mid-cut, has the same topology at rest positions
      # (checked below by the tet count).
      mkdir -p "$scratch/$mesh/rest"
      "$softcut" run "$scene" --out "$scratch/$mesh/rest-run-$name" --quiet "${mesh_set[@]}" \
        --set cutter.variant="$variant" --set cutter.snap_threshold="$snap" --set output.pictures=none \
        --set output.frames=false --set gravity=[0,0,0] --set time.duration="$mid"
      local pvd="$scratch/$mesh/rest-run-$name/scene.pvd"
      cp "$scratch/$mesh/rest-run-$name/$(frame_at "$pvd" "$mid")" "$scratch/$mesh/rest/$name.vtu"
      local tets_rest tets_mid c_tets
      tets_rest=$(awk -F: '/"tets"/{gsub(/[ ,]/, "", $2); print $2}' "$scratch/$mesh/rest-run-$name/summary.json")
      c_tets=$(column "$dir/$name/metrics.csv" tets)
      tets_mid=$(awk -F, -v s="$mid_step" -v c="$c_tets" '$1 == s {print $c}' "$dir/$name/metrics.csv")
      if [[ $tets_rest != "$tets_mid" ]]; then
        echo "paper_figures: $mesh $name: the run without gravity has $tets_rest tets at mid-cut, the run $tets_mid" >&2
        exit 1
      fi
    fi
    rm -rf "$dir/$name/frames" "$dir/$name/scene.pvd"
  done

  local csv="$dir/${variants[0]}/metrics.csv"
  local c_time c_tets c_avgd c_qar c_del c_upd c_lag_s c_lag_c tets0
  c_time=$(column "$csv" time); c_tets=$(column "$csv" tets); c_avgd=$(column "$csv" AvgD)
  c_qar=$(column "$csv" QAR); c_del=$(column "$csv" temporary_deletions); c_upd=$(column "$csv" temporary_updates)
  c_lag_s=$(column "$csv" incision_lag_surface); c_lag_c=$(column "$csv" incision_lag_core)
  local xlabel="time [s] (the blade is in the organ from $enter s to $leave s)"
  tets0=$(awk -F, -v c="$c_tets" 'NR==2{print $c}' "$csv")
  plot "$dir" element_growth.png "$mesh: element growth (cf. Fig. 7)" "tets / initial tets" "$xlabel" "$c_time:(\$$c_tets/$tets0)"
  plot "$dir" avgd.png "$mesh: average volume deviation AvgD (cf. Fig. 8)" "AvgD [%]" "$xlabel" "$c_time:(100*\$$c_avgd)"
  plot "$dir" qar.png "$mesh: mean edge aspect ratio QAR (cf. Fig. 9)" "QAR" "$xlabel" "$c_time:$c_qar"
  plot "$dir" lag_surface.png "$mesh: lag of the incision behind the cut, at the surface (cf. Fig. 12)" "lag [mm]" "$xlabel" "$c_time:(1000*\$$c_lag_s)"
  # The core lag is undefined (an empty field) while the blade cuts no core tet; on liver2 it never does.
  local no_core_lag=""
  if ! awk -F, -v c="$c_lag_c" 'NR > 2 && $c != "" {found=1} END{exit !found}' "$csv"; then
    no_core_lag="set xrange [0:*]; set yrange [0:1]; set label 1 'the blade cuts no core tet: no core lag' at graph 0.5, graph 0.5 center"
  fi
  plot "$dir" lag_core.png "$mesh: lag of the incision behind the cut, in the core (cf. Fig. 12)" "lag [mm]" "$xlabel" "$c_time:(1000*\$$c_lag_c)" "$no_core_lag"
  # Cumulative temporary operations: awk sums the per-step counts into a side file per variant.
  for variant in "${variants[@]}"; do
    awk -F, -v t="$c_time" -v d="$c_del" -v u="$c_upd" 'NR==1{print "time,deletions,updates"; next}
      {sd+=$d; su+=$u; print $t "," sd "," su}' "$dir/$variant/metrics.csv" > "$dir/$variant/temporary.csv"
  done
  # Deletions solid, updates dashed; the variants without temporary operations are left out.
  local lines=() i
  for i in "${!variants[@]}"; do
    variant=${variants[i]}
    awk -F, 'NR>1 && ($2 > 0 || $3 > 0) {found=1} END{exit !found}' "$dir/$variant/temporary.csv" || continue
    lines+=("'$dir/$variant/temporary.csv' using 1:2 with lines $(style "$i") title '$variant deletions'")
    lines+=("'$dir/$variant/temporary.csv' using 1:3 with lines $(style "$i") dt 2 title '$variant updates'")
  done
  (IFS=','; gnuplot <<GNUPLOT
set terminal pngcairo size 1000,560
set output '$dir/temporary_operations.png'
set datafile separator ','
set key outside right font ',9' spacing 0.9
set grid
set title '$mesh: temporary sub-tet deletions and updates, cumulative (cf. Fig. 10)'
set xlabel '$xlabel'
set ylabel 'operations'
plot ${lines[*]}
GNUPLOT
  )

  # Mid-cut renders (Fig. 12): the surface of the sagging organ, and a cut-away through the cut
  # plane (keeping the tets on the held side, x <= cut_x) of the same topology at rest, seen along
  # -x: the incised part of the cut plane is the organ's own boundary (surface colour), the part the
  # blade has not opened yet shows the cut-away's inside colour.
  local surface_tiles=() volume_tiles=() refused=()
  for name in "${rendered[@]}"; do
    echo "paper_figures: $mesh $name renders" >&2
    # softcut render checks the mesh it reads; a mesh it refuses gets a tile saying so, and the
    # message goes into the report.
    if ! "$softcut" render "$scratch/$mesh/rest/$name.vtu" "$scratch/$mesh/volume-$name.png" --size 400,300 \
        --view 90,90 --cut-away "$cut_x,0,0,1,0,0" > /dev/null 2> "$scratch/$mesh/render-error-$name.txt"; then
      refused+=("$name")
      gnuplot <<GNUPLOT
set terminal pngcairo size 400,300
set output '$scratch/$mesh/volume-$name.png'
unset border; unset tics; unset key
set label 1 "softcut render refused this mesh\n(see the report)" at graph 0.5, graph 0.5 center font ',12'
plot [0:1] [0:1] NaN
GNUPLOT
    fi
    surface_tiles+=("$scratch/$mesh/surface-$name.png")
    volume_tiles+=("$scratch/$mesh/volume-$name.png")
  done
  contact_sheet "$dir/surface_mid_cut.png" 800 500 "${surface_tiles[@]}"
  contact_sheet "$dir/volume_mid_cut.png" 400 300 "${volume_tiles[@]}"

  local mesh_path counts
  mesh_path=$("$softcut" validate "$scene" "${mesh_set[@]}" | awk '/^  mesh/{print $2}')
  counts=$("$softcut" info "$mesh_path" | awk '/^  tets/{gsub(/[(),]/, ""); print $2 " tets, hull " $4 ", core " $6}')
  [[ $file == - ]] && file=$(basename "$mesh_path")
  {
    echo "## $mesh"
    echo
    echo "Scene \`$scene\` ($counts; mesh \`$file\`), dt $dt s; the blade is in the organ"
    echo "from $enter s to $leave s. Plots and renders in [$mesh/]($mesh/)."
    echo
    echo "| variant | tets after / before | most tets during / before | final QAR | final AvgD | temporary deletions | temporary updates | mean lag surface / core [mm] |"
    echo "|---|---|---|---|---|---|---|---|"
    for variant in "${variants[@]}"; do
      awk -F, -v v="$variant" -v n="$c_tets" -v q="$c_qar" -v a="$c_avgd" -v d="$c_del" -v u="$c_upd" \
          -v ls="$c_lag_s" -v lc="$c_lag_c" \
        'NR==2{t0=$n} NR>1{sd+=$d; su+=$u; t=$n; if ($n > most) most=$n; qq=$q; aa=$a;
                           if (NR > 2 && $ls != "") {s1+=$ls; n1++} if (NR > 2 && $lc != "") {s2+=$lc; n2++}}
         END{printf "| %s | %.3f | %.3f | %.3f | %.1f %% | %d | %d | %s / %s |\n", v, t/t0, most/t0, qq, 100*aa, sd, su,
                    n1 ? sprintf("%.2f", 1000*s1/n1) : "-", n2 ? sprintf("%.2f", 1000*s2/n2) : "-"}' \
        "$dir/$variant/metrics.csv"
    done
    echo
  } > "$scratch/report-$mesh-table.md"
  {
    echo
    echo "![element growth]($mesh/element_growth.png) ![AvgD]($mesh/avgd.png)"
    echo "![QAR]($mesh/qar.png) ![temporary operations]($mesh/temporary_operations.png)"
    echo "![lag at the surface]($mesh/lag_surface.png) ![lag in the core]($mesh/lag_core.png)"
    echo
    echo "Mid-cut (t = $mid s, the blade halfway through the organ), left to right and top to bottom:"
    echo "${rendered[*]}. Surface view of the sagging organ:"
    echo
    echo "![surface views mid-cut]($mesh/surface_mid_cut.png)"
    echo
    echo "Volume view: the same topology at rest (the run without gravity, stopped at mid-cut; the cut is"
    echo "made on the rest shape, so its tets are the run's: the script checks the count), cut away at the"
    echo "cut plane x = $cut_x m (held side kept),"
    echo "seen along the cut plane's normal, the blade coming in from the left: the incised part of the"
    echo "plane is flat and surface-coloured, the part not yet opened shows the light inside colour"
    echo "(the jagged faces of the uncut tets the cut-away leaves standing)."
    echo
    echo "![volume views mid-cut]($mesh/volume_mid_cut.png)"
    echo
    for name in "${refused[@]}"; do
      echo "\`softcut render\` refused the $name mid-cut mesh at rest (its tile is blank):"
      echo
      echo '```'
      sed "s|$scratch/||" "$scratch/$mesh/render-error-$name.txt"
      echo '```'
      echo
    done
  } > "$scratch/report-$mesh-figures.md"
}

meshes=()
for row in "${mesh_table[@]}"; do
  read -r -a fields <<< "$row"
  if ((${#selected[@]})); then
    keep=0
    for s in "${selected[@]}"; do [[ $s == "${fields[0]}" ]] && keep=1; done
    ((keep)) || continue
  fi
  meshes+=("${fields[0]}")
  cut_mesh "${fields[@]}"
done
((${#meshes[@]})) || { echo "paper_figures.sh: no mesh selected (kidney, liver2, bunny)" >&2; exit 2; }

{
  echo "# Paper reproduction: one cut through the kidney-like mesh and two real meshes"
  echo
  echo "Made by \`$command_line\` on $(uname -n) ($(nproc) cores, load average $load_at_start at the"
  echo "start, shared with other work), $(date -u +%Y-%m-%d); it took $((SECONDS - started)) s."
  echo "Every run goes through \`softcut run\` with \`--set cutter.variant=... --set cutter.snap_threshold=...\`;"
  echo "the cut is made on the rest shape; -snapN = N % snapping. Meshes: ${meshes[*]}."
  echo
  echo "The paper (its Figs. 7-9 on its own kidney mesh): SS almost triples the tets, shortcut SS doubles"
  echo "them, hybrid grows them 1.5x; final QAR 0.38 (SS), 0.415 (shortcut), 0.469 (hybrid), 0.472 / 0.482"
  echo "(hybrid with 5 % / 15 % snapping), 0.476 / 0.495 (MES with 5 % / 15 %); AvgD 73.6 % for hybrid with 15 %."
  echo "Its Fig. 12: non-progressive cutting lags behind the blade on the surface and inside, progressive"
  echo "cutting fits the blade everywhere, hybrid cutting fits it on the surface and lags only in the core."
  echo
  # What the numbers show, per mesh, is written by hand in benchmarks/paper/findings-<mesh>.md.
  for mesh in "${meshes[@]}"; do
    cat "$scratch/report-$mesh-table.md" "benchmarks/paper/findings-$mesh.md" "$scratch/report-$mesh-figures.md"
  done
} > "$out/report.md"
echo "paper_figures: wrote $out/report.md in $((SECONDS - started)) s" >&2
