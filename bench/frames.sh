#!/usr/bin/env bash
# bench/frames: the time per frame of icgrid before and after the steady
# direct light (issue 10), and of Radiance 6.0's rpict, on the same frames:
# the demo walk (scenes/corridor, make demo's options) and the Cornell box's
# walk. Every frame is a fresh job on one core (-n 1; rpict has one), so the
# three compare side by side in one run. "Before" is icgrid built from
# $FRAMES_BASELINE (default 0d466bc, the last commit before the change) in a
# git worktree under $BUILD/baseline; it is skipped when that cannot be
# built (no git history). rpict gets the same view, size and ambient options,
# -lw 0, and its defaults otherwise.
# usage: bench/frames.sh [OUTDIR]       (make bench runs it)
# env: FRAMES_SIZE (160: -x, and -y at 3/4), FRAMES_BASELINE
set -euo pipefail
cd "$(dirname "$0")/.."
: "${BUILD:=build}"
icgrid=${ICGRID:-$PWD/bin/icgrid}
# shellcheck source=bench/lib.sh
. bench/lib.sh
out=$(bench_out "${1:-$(mktemp -d)}") # absolute: the scenes' folders are entered for oconv
width=${FRAMES_SIZE:-160}
height=$((width * 3 / 4))
baseline_ref=${FRAMES_BASELINE:-0d466bc}
# shellcheck source=tests/radiance/env.sh
. tests/radiance/env.sh
radiance_env

# The baseline icgrid, built once; prints its path, or nothing.
baseline_icgrid() {
    local dir=$PWD/$BUILD/baseline
    if [[ ! -x $dir/bin/icgrid ]]; then
        git rev-parse --verify -q "$baseline_ref^{commit}" >/dev/null || return 0
        rm -rf "$dir"
        git worktree prune
        git worktree add -f --detach "$dir" "$baseline_ref" >/dev/null 2>&1 || return 0
        make -C "$dir" -j2 bin/icgrid >"$out/baseline-build.log" 2>&1 || return 0
    fi
    printf '%s' "$dir/bin/icgrid"
}

# wall SECONDS of a command, its output discarded
wall() {
    local t0 t1
    t0=$(bench_now)
    "$@" >/dev/null 2>&1
    t1=$(bench_now)
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }'
}

# bench_walk NAME SCENE_DIR SCENE PATH "FRAMES" AMBIENT...
bench_walk() {
    local name=$1 dir=$2 scene=$3 path=$4 frames=$5
    shift 5
    local ambient=("$@") before after rad f
    local base="$out/$name"
    mkdir -p "$base"
    (cd "$dir" && oconv -f "$scene" >"$base/scene.oct")
    echo "| frame | before (s) | after (s) | after / before | rpict (s) | after / rpict | shadow rays a pixel before → after |"
    echo "|---|---:|---:|---:|---:|---:|---|"
    local sum_b=0 sum_a=0 sum_r=0
    for f in $frames; do
        local view
        view=$(sed -n "$((f + 1))p" "$dir/$path")
        after=$(wall "$icgrid" render -vf "$dir/$path" --frame "$f" -x "$width" -y "$height" "${ambient[@]}" -n 1 -q \
            --stats "$base/after_$f.json" -o "$base/after_$f.exr" "$dir/$scene")
        before=-
        if [[ -n $old ]]; then
            before=$(wall "$old" render -vf "$dir/$path" --frame "$f" -x "$width" -y "$height" "${ambient[@]}" -n 1 -q \
                --stats "$base/before_$f.json" -o "$base/before_$f.exr" "$dir/$scene")
        fi
        # shellcheck disable=SC2086 # the view line is words
        rad=$(wall rpict $view -x "$width" -y "$height" "${ambient[@]}" -lw 0 -o "$base/rpict_$f.hdr" "$base/scene.oct")
        [[ -s $base/rpict_$f.hdr ]] || rad=-
        local rays_b=- rays_a
        rays_a=$(shadow_per_pixel "$base/after_$f.json")
        [[ -n $old ]] && rays_b=$(shadow_per_pixel "$base/before_$f.json")
        echo "| $f | $before | $after | $(ratio "$after" "$before") | $rad | $(ratio "$after" "$rad") | $rays_b → $rays_a |"
        sum_a=$(awk -v a="$sum_a" -v b="$after" 'BEGIN { print a + b }')
        [[ $before != - ]] && sum_b=$(awk -v a="$sum_b" -v b="$before" 'BEGIN { print a + b }')
        [[ $rad != - ]] && sum_r=$(awk -v a="$sum_r" -v b="$rad" 'BEGIN { print a + b }')
    done
    echo "| all | $sum_b | $sum_a | $(ratio "$sum_a" "$sum_b") | $sum_r | $(ratio "$sum_a" "$sum_r") | |"
}

ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b + 0 > 0) printf "%.2f", a / b; else print "-" }'; }

# shadow rays over camera rays in a --stats file
shadow_per_pixel() {
    awk -F'[:,}]' '{ for (i = 1; i <= NF; i++) { if ($i ~ /"camera"/) c = $(i + 1); if ($i ~ /"shadow"/) s = $(i + 1) } }
        END { if (c > 0) printf "%.1f", s / c; else print "-" }' "$1"
}

old=$(baseline_icgrid)
[[ -n $old ]] || echo "(no baseline: $baseline_ref could not be built here; 'before' is left out)"
echo "Time per frame, one core each, ${width}x$height; before: icgrid $baseline_ref, after: this icgrid, rpict: Radiance 6.0"
echo
echo "demo walk (scenes/corridor/walk.vf, -ab 2 -aa 0.2 -ad 512 -as 128):"
echo
bench_walk corridor scenes/corridor corridor.rad walk.vf "0 80 160 239" -ab 2 -aa 0.2 -ad 512 -as 128
echo
echo "Cornell box walk (scenes/cornell/walk.vf, -ab 2 -aa 0.2 -ad 1024 -as 256):"
echo
bench_walk cornell scenes/cornell cornell.rad walk.vf "0 40 79" -ab 2 -aa 0.2 -ad 1024 -as 256
echo
echo "frames and statistics: $out"
