#!/usr/bin/env bash
# bench/predict: the makespan of a two-pass run, and of a single-pass one,
# predicted for a cluster of K = 1 to 200 nodes from what was measured here:
# the per-job times of a finished run of each mode (their stats/*.json), and
# the cost of a Slurm task and of a dependency, measured on the one-node
# Slurm cluster of scripts/grid/slurm-local.sh (started for it, and stopped
# again if this script started it).
#
# The model (docs/CLUSTER.md, "What it costs"), with C job slots a node and
# S the start of a task:
#   two passes: 1 s submission
#               + pass 1: waves of ceil(keyframes / KC) x (longest keyframe + S)
#               + a dependency + the merge (measured; one node)
#               + a dependency + pass 2: max(longest frame, sum of frames / KC)
#                 + S x ceil(frames / KC)
#               + a dependency + the evaluation (measured; one node)
#   single pass: 1 s + pass 2 of its own frames + a dependency + the evaluation
# Writes DIR/predict.csv and, with gnuplot, DIR/predict.png.
#
# usage: bench/predict.sh TWOPASS_DIR SINGLEPASS_DIR [OUTDIR]
#        (bench/growth.sh's twopass240 and singlepass240, as make bench runs it)
# env: PREDICT_SLOTS (slots a node; default this machine's cores),
#      PREDICT_TASK_S, PREDICT_DEPENDENCY_S (skip the Slurm measurement)
set -euo pipefail
cd "$(dirname "$0")/.."
two=${1:?usage: bench/predict.sh TWOPASS_DIR SINGLEPASS_DIR [OUTDIR]}
one=${2:?usage: bench/predict.sh TWOPASS_DIR SINGLEPASS_DIR [OUTDIR]}
# shellcheck source=bench/lib.sh
. bench/lib.sh
out=$(bench_out "${3:-$(mktemp -d)}")
slots=${PREDICT_SLOTS:-$(nproc)}

# total seconds of each job's --stats file matching a glob, one a line
job_seconds() {
    local f
    for f in "$@"; do
        grep -o '"seconds": {[^}]*}' "$f" | grep -o '"total": [0-9.]*' | awk '{print $2}'
    done
}
phase_seconds() { sed -n 's/^phases=//p' "$1/stats/timing.txt" | tr ',' '\n' | awk -v p="$2" '$0 ~ p {print $(NF - 1)}'; }

# ---- the cost of a Slurm task and of a dependency ----
task_s=${PREDICT_TASK_S:-} dep_s=${PREDICT_DEPENDENCY_S:-}
if [[ -z $task_s || -z $dep_s ]]; then
    started=0
    if ! scripts/grid/slurm-local.sh status >/dev/null 2>&1; then
        scripts/grid/slurm-local.sh start >/dev/null
        started=1
    fi
    dir=${ICGRID_SLURM_DIR:-${TMPDIR:-/tmp}/icgrid-slurm-$(id -u)}
    # shellcheck source=/dev/null
    . "$dir/env"
    # warm up first: a cluster just started schedules its first tasks slowly
    # (4.2 s a task a slot measured, against 1.0 s once it runs)
    sbatch --quiet --wait --array=1-4 --output=/dev/null --wrap true >/dev/null
    t0=$(bench_now)
    sbatch --quiet --wait --array=1-20 --output=/dev/null --wrap true >/dev/null
    t1=$(bench_now)
    j1=$(sbatch --parsable --output=/dev/null --wrap true)
    j2=$(sbatch --parsable --output=/dev/null --dependency=afterok:"$j1" --wrap true)
    j3=$(sbatch --parsable --output=/dev/null --dependency=afterok:"$j2" --wrap true)
    sbatch --quiet --wait --output=/dev/null --dependency=afterok:"$j3" --wrap true >/dev/null
    t2=$(bench_now)
    cpus=$(sinfo -h -o %C | awk -F/ '{print $4}')
    task_s=$(awk -v a="$t0" -v b="$t1" -v c="$cpus" 'BEGIN { printf "%.2f", (b - a) * c / 20 }')
    dep_s=$(awk -v a="$t1" -v b="$t2" 'BEGIN { printf "%.2f", (b - a) / 4 }')
    ((started)) && scripts/grid/slurm-local.sh stop >/dev/null
    echo "Slurm, measured on the local one-node cluster: a task costs $task_s s a slot, a dependency $dep_s s"
else
    echo "Slurm costs given: a task $task_s s, a dependency $dep_s s"
fi

# ---- what the runs measured ----
keyframes=$(job_seconds "$two"/stats/prepass_*.json | awk '{ if ($1 > m) m = $1; n++ } END { printf "%d %.3f", n, m }')
frames2=$(job_seconds "$two"/stats/frame_*.json | awk '{ s += $1; if ($1 > m) m = $1; n++ } END { printf "%d %.3f %.3f", n, s, m }')
frames1=$(job_seconds "$one"/stats/frame_*.json | awk '{ s += $1; if ($1 > m) m = $1; n++ } END { printf "%d %.3f %.3f", n, s, m }')
merge_s=$(phase_seconds "$two" merge)
eval2=$(phase_seconds "$two" evaluate)
eval1=$(phase_seconds "$one" evaluate)
echo "two passes: $keyframes (keyframes, longest s); frames, sum s, longest s: $frames2; merge $merge_s s; evaluation $eval2 s"
echo "single pass: frames, sum s, longest s: $frames1; evaluation $eval1 s"
echo

awk -v kf="$keyframes" -v f2="$frames2" -v f1="$frames1" -v merge="$merge_s" -v e2="$eval2" -v e1="$eval1" \
    -v S="$task_s" -v D="$dep_s" -v C="$slots" -v csv="$out/predict.csv.tmp" '
    function ceil(x) { return x == int(x) ? x : int(x) + 1 }
    function pass2(n, sum, longest, slots) { return (longest > sum / slots ? longest : sum / slots) + S * ceil(n / slots) }
    BEGIN {
        split(kf, k, " "); split(f2, t, " "); split(f1, o, " ")
        print "nodes,slots,twopass_s,singlepass_s" > csv
        print "| nodes | slots | two passes s | single pass s | single / two |"
        print "|---:|---:|---:|---:|---:|"
        for (K = 1; K <= 200; K++) {
            slots = K * C
            two = 1 + ceil(k[1] / slots) * (k[2] + S) + D + merge + D + pass2(t[1], t[2], t[3], slots) + D + e2
            one = 1 + pass2(o[1], o[2], o[3], slots) + D + e1
            printf "%d,%d,%.2f,%.2f\n", K, slots, two, one > csv
            if (K == 1 || K == 2 || K == 5 || K == 10 || K == 20 || K == 50 || K == 100 || K == 200)
                printf "| %d | %d | %.1f | %.1f | %.2fx |\n", K, slots, two, one, one / two
        }
    }'
mv -f "$out/predict.csv.tmp" "$out/predict.csv"
if command -v gnuplot >/dev/null; then
    gnuplot <<EOF
set terminal pngcairo size 800,500
set output "$out/predict.png.tmp"
set datafile separator ","
set key right top
set xlabel "nodes ($slots job slots each)"
set ylabel "predicted makespan (s)"
set logscale xy
plot "$out/predict.csv" every ::1 using 1:3 with lines lw 2 title "two passes", \
     "$out/predict.csv" every ::1 using 1:4 with lines lw 2 title "single pass"
EOF
    mv -f "$out/predict.png.tmp" "$out/predict.png"
    echo
    echo "plot: $out/predict.png"
fi
