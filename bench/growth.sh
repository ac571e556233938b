#!/usr/bin/env bash
# bench/growth: how the makespan grows with the length of the walk. The demo
# corridor's key views (scenes/corridor/walk.keys.vf) made into paths of 30,
# 60, 120 and 240 frames (icgrid path --frames N, so every path covers the
# same corridor, more densely), each rendered by the pipeline on this
# machine in both modes (single pass: every frame its own empty cache; two
# passes: keyframes, merge, every frame from the merged cache), with the
# demo's options. Prints a table and writes DIR/growth.csv and, when gnuplot
# is there, DIR/growth.png.
#
# usage: bench/growth.sh [OUTDIR]              (make bench runs it)
# env: GROWTH_FRAMES ("30 60 120 240"), GROWTH_SIZE (160: -x; -y is 3/4),
#      GROWTH_KEYFRAMES (8)
set -euo pipefail
cd "$(dirname "$0")/.."
icgrid=${ICGRID:-$PWD/bin/icgrid}
# shellcheck source=bench/lib.sh
. bench/lib.sh
out=$(bench_out "${1:-$(mktemp -d)}")
width=${GROWTH_SIZE:-160}
height=$((width * 3 / 4))
keyframes=${GROWTH_KEYFRAMES:-8}
options=(-x "$width" -y "$height" -ab 2 -aa 0.2 -ad 512 -as 128)

makespan() { sed -n 's/^makespan=//p' "$1/stats/timing.txt"; }
records() { "$icgrid" cache info "$1/merged.icc" | awk '/^records:/ {print $2}'; }

echo "## bench/growth ($(date -u +%Y-%m-%d), $(nproc) cores): the corridor walk, ${width}x$height, ${options[*]:4}"
echo
echo "| frames | single pass s | two passes s | single / two | s a frame, two passes | merged records |"
echo "|---:|---:|---:|---:|---:|---:|"
echo "frames,singlepass_s,twopass_s,merged_records" >"$out/growth.csv.tmp"
for n in ${GROWTH_FRAMES:-30 60 120 240}; do
    path=$out/walk$n.vf
    "$icgrid" path --frames "$n" -o "$path" scenes/corridor/walk.keys.vf
    for mode in singlepass twopass; do
        rm -rf "$out/$mode$n"
        ICGRID=$icgrid scripts/grid/pipeline --mode "$mode" --keyframes "$keyframes" --out "$out/$mode$n" \
            "${options[@]}" "$path" scenes/corridor/corridor.rad >"$out/$mode$n.log" 2>&1
    done
    one=$(makespan "$out/singlepass$n") two=$(makespan "$out/twopass$n") rec=$(records "$out/twopass$n")
    awk -v n="$n" -v a="$one" -v b="$two" -v r="$rec" \
        'BEGIN { printf "| %d | %.1f | %.1f | %.2fx | %.3f | %s |\n", n, a, b, a / b, b / n, r }'
    echo "$n,$one,$two,$rec" >>"$out/growth.csv.tmp"
done
mv -f "$out/growth.csv.tmp" "$out/growth.csv"
if command -v gnuplot >/dev/null; then
    gnuplot <<EOF
set terminal pngcairo size 800,500
set output "$out/growth.png.tmp"
set datafile separator ","
set key left top
set xlabel "frames of the walk"
set ylabel "makespan (s), ${width}x$height, $(nproc) cores"
set logscale xy
plot "$out/growth.csv" every ::1 using 1:2 with linespoints title "single pass", \
     "$out/growth.csv" every ::1 using 1:3 with linespoints title "two passes"
EOF
    mv -f "$out/growth.png.tmp" "$out/growth.png"
    echo
    echo "plot: $out/growth.png"
fi
