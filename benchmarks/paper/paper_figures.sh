#!/usr/bin/env bash
# Paper reproduction, first part (Zhang et al. 2009, Figs. 7-10): one scalpel cut through the
# kidney-like mesh with every cutter variant that is built, through `softcut run` as a user would
# run it. Writes, under OUT (default benchmarks/results/paper-figures):
#   <variant>/metrics.csv, summary.json      the runs (no frames)
#   element_growth.png, avgd.png, qar.png, temporary_operations.png
#   report.md                                 the table beside the paper's figures
# Usage: benchmarks/paper/paper_figures.sh [--out DIR] [--softcut PATH]
# Needs gnuplot (scripts/install-deps.sh installs gnuplot-nox). Takes about a minute on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=benchmarks/results/paper-figures
softcut=./build/softcut
while (($#)); do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --softcut) softcut=$2; shift 2 ;;
    *) echo "paper_figures.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
scene=scenes/kidney-hybrid-cut.json
# Runs as variant[:snap threshold]; each writes to a folder named after it (hybrid-snap5, ...).
runs=(progressive-ss progressive-ss-shortcut hybrid hybrid:0.05 hybrid:0.15 mes mes:0.05 mes:0.15
      element-deletion)
variants=()
mkdir -p "$out"

for run in "${runs[@]}"; do
  variant=${run%%:*}
  snap=0
  name=$variant
  if [[ $run == *:* ]]; then
    snap=${run#*:}
    name="$variant-snap$(awk -v s="$snap" 'BEGIN{printf "%d", 100*s + 0.5}')"
  fi
  variants+=("$name")
  echo "paper_figures: $name" >&2
  "$softcut" run "$scene" --out "$out/$name" --quiet \
    --set cutter.variant="$variant" --set cutter.snap_threshold="$snap" \
    --set output.frames=false --set output.pictures=none
  rm -rf "$out/$name/frames" "$out/$name/scene.pvd"
done

# Column numbers by header name, so the plots follow metrics.csv if its columns move.
column() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
csv="$out/${variants[0]}/metrics.csv"
c_time=$(column "$csv" time); c_tets=$(column "$csv" tets); c_avgd=$(column "$csv" AvgD)
c_qar=$(column "$csv" QAR); c_del=$(column "$csv" temporary_deletions); c_upd=$(column "$csv" temporary_updates)
c_lag_s=$(column "$csv" incision_lag_surface); c_lag_c=$(column "$csv" incision_lag_core)

plot() {  # plot FILE TITLE YLABEL USING
  local file=$1 title=$2 ylabel=$3 using=$4 lines=()
  for variant in "${variants[@]}"; do
    lines+=("'$out/$variant/metrics.csv' using $using with lines lw 2 title '$variant'")
  done
  local IFS=','
  gnuplot <<GNUPLOT
set terminal pngcairo size 800,500
set output '$out/$file'
set datafile separator ','
set key top left
set grid
set title '$title'
set xlabel 'time [s] (the blade cuts from 0.2 s to 0.8 s)'
set ylabel '$ylabel'
plot ${lines[*]}
GNUPLOT
}
tets0=$(awk -F, -v c="$c_tets" 'NR==2{print $c}' "$csv")
plot element_growth.png "Element growth (cf. Fig. 7)" "tets / initial tets" "$c_time:(\$$c_tets/$tets0)"
plot avgd.png "Average volume deviation AvgD (cf. Fig. 8)" "AvgD [%]" "$c_time:(100*\$$c_avgd)"
plot qar.png "Mean edge aspect ratio QAR (cf. Fig. 9)" "QAR" "$c_time:$c_qar"
plot lag_surface.png "Lag of the incision behind the cut, at the surface (cf. Fig. 12)" "lag [mm]" "$c_time:(1000*\$$c_lag_s)"
plot lag_core.png "Lag of the incision behind the cut, in the core (cf. Fig. 12)" "lag [mm]" "$c_time:(1000*\$$c_lag_c)"
# Cumulative temporary operations: awk sums the per-step counts into a side file per variant.
for variant in "${variants[@]}"; do
  awk -F, -v t="$c_time" -v d="$c_del" -v u="$c_upd" 'NR==1{print "time,deletions,updates"; next}
    {sd+=$d; su+=$u; print $t "," sd "," su}' "$out/$variant/metrics.csv" > "$out/$variant/temporary.csv"
done
lines=()
for variant in "${variants[@]}"; do
  lines+=("'$out/$variant/temporary.csv' using 1:2 with lines lw 2 title '$variant deletions'")
  lines+=("'$out/$variant/temporary.csv' using 1:3 with lines lw 2 dt 2 title '$variant updates'")
done
(IFS=','; gnuplot <<GNUPLOT
set terminal pngcairo size 800,500
set output '$out/temporary_operations.png'
set datafile separator ','
set key top left
set grid
set title 'Temporary sub-tet deletions and updates, cumulative (cf. Fig. 10)'
set xlabel 'time [s]'
set ylabel 'operations'
plot ${lines[*]}
GNUPLOT
)

{
  echo "# Paper reproduction: one cut through the kidney-like mesh"
  echo
  echo "Made by \`benchmarks/paper/paper_figures.sh\` on $(uname -n) ($(nproc) cores), $(date -u +%Y-%m-%d)."
  echo "Scene \`$scene\` (3562 tets, hull 2399, core 1163), the cut made on the rest shape; -snapN = N % snapping."
  echo
  echo "| variant | tets after / before | most tets during / before | final QAR | final AvgD | temporary deletions | temporary updates | mean lag surface / core [mm] |"
  echo "|---|---|---|---|---|---|---|---|"
  for variant in "${variants[@]}"; do
    awk -F, -v v="$variant" -v n="$c_tets" -v q="$c_qar" -v a="$c_avgd" -v d="$c_del" -v u="$c_upd" \
        -v ls="$c_lag_s" -v lc="$c_lag_c" \
      'NR==2{t0=$n} NR>1{sd+=$d; su+=$u; t=$n; if ($n > most) most=$n; qq=$q; aa=$a;
                         if ($ls != "") {s1+=$ls; n1++} if ($lc != "") {s2+=$lc; n2++}}
       END{printf "| %s | %.3f | %.3f | %.3f | %.1f %% | %d | %d | %s / %s |\n", v, t/t0, most/t0, qq, 100*aa, sd, su,
                  n1 ? sprintf("%.2f", 1000*s1/n1) : "-", n2 ? sprintf("%.2f", 1000*s2/n2) : "-"}' \
      "$out/$variant/metrics.csv"
  done
  echo
  echo "The paper (its Figs. 7-9 on its own kidney mesh): SS almost triples the tets, shortcut SS doubles"
  echo "them, hybrid grows them 1.5x; final QAR 0.38 (SS), 0.415 (shortcut), 0.469 (hybrid), 0.472 / 0.482"
  echo "(hybrid with 5 % / 15 % snapping), 0.476 / 0.495 (MES with 5 % / 15 %); AvgD 73.6 % for hybrid with 15 %."
  echo
  echo "## Where the paper's orderings hold, where not, and why"
  echo
  echo "- The three progressive variants end with the same tets: softcut's SS patterns reuse the MES"
  echo "  topology of the matching class (cutting/README.md), so a tet ends with the same sub-tets whether"
  echo "  it went through temporary states or took a shortcut. The paper's SS patterns add points on every"
  echo "  incised face, which is why its SS almost triples the tets. Building those patterns is open."
  echo "- Temporary deletions and updates are identical with shortcuts on and off, so no tet was crossed"
  echo "  within one step: the blade moves 0.67 mm per step against tets of about 5 mm. (At dt = 0.05 s,"
  echo "  6.7 mm per step, the end state is again the same, for the reason above.)"
  echo "- mes (non-progressive: each tet cut once after the blade has left it) ends with the same tets as"
  echo "  the progressive variants, since they share the MES end patterns; during the cut it has fewer"
  echo "  tets (waiting tets stay whole or are only refined where a cut neighbour split their edges), and"
  echo "  its temporary operations are the re-refinements of waiting tets that keep the mesh conforming"
  echo "  (the paper counts none: it does not keep a conforming mesh between steps)."
  echo "- hybrid is now the paper's: hull tets progressive (SS, front nodes following the blade), core tets"
  echo "  non-progressive; it ends with the same tets as the others (same end patterns), fewer during the cut."
  echo "- Element deletion removes the touched tets: fewer tets, quality kept, volume lost."
  echo "- Snapping (mes: every vertex; hybrid: core vertices only, as in the paper) moves a vertex within"
  echo "  N % of a crossing onto the cut instead of subdividing next to it. In this run it raises the final"
  echo "  QAR and lowers AvgD and the tet count, more at 15 % than at 5 %, and more for mes than for the"
  echo "  hybrid: the paper's ordering (MES 0.476 / 0.495 above hybrid 0.472 / 0.482)."
  echo "- The hybrid replaces and updates fewer temporary sub-tets than progressive SS (Fig. 10's"
  echo "  ordering: only hull tets carry temporary sub-tets) and its incision lags only in the core, mes's"
  echo "  at the surface too (Fig. 12: lag = how far the open incision is behind the farthest edge the"
  echo "  blade crossed; metrics.csv incision_lag_surface / _core)."
  echo
  echo "![element growth](element_growth.png) ![AvgD](avgd.png)"
  echo "![QAR](qar.png) ![temporary operations](temporary_operations.png)"
  echo "![lag at the surface](lag_surface.png) ![lag in the core](lag_core.png)"
} > "$out/report.md"
echo "paper_figures: wrote $out/report.md" >&2
