#!/usr/bin/env bash
# bench/equal_error: icgrid against Radiance 6.0's rpict at equal error, one
# core each, side by side in one run. For each scene: a converged reference
# (icgrid brute force, rendered twice with different seeds, so that its own
# noise can be taken out of every error); rpict at the given settings
# (rendered at 4x and at 2x the size and box-filtered down: 16 and 4
# samples a pixel, as icgrid's --spp 16 and 4); and icgrid (-n 1) over a
# grid of -aa, -ad and --spp.
# Error: relative RMSE of luminance between the picture and the reference,
# over the picture's mean luminance (imgcmp takes the mean of its second
# image, and rpict's raw pictures must come second), visible lights and
# their neighbours left out (tests/tools/imgcmp --clamp 1). For every
# rpict point the table names the cheapest icgrid point with no larger
# error, and the ratio of their times: the per-core speed-up at equal error.
#
# usage: bench/equal_error.sh [OUTDIR]          (make bench runs it)
# env: EQ_SCENES ("indirect doorway"), EQ_REF_SPP (4096), EQ_QUICK=1 (a
#      smaller grid)
set -euo pipefail
cd "$(dirname "$0")/.."
: "${BUILD:=build}"
icgrid=${ICGRID:-$PWD/bin/icgrid}
imgcmp=${TOOLS:-$PWD/$BUILD/tools}/imgcmp
# shellcheck source=bench/lib.sh
. bench/lib.sh
out=$(bench_out "${1:-$(mktemp -d)}")
ref_spp=${EQ_REF_SPP:-4096}
# shellcheck source=tests/radiance/env.sh
. tests/radiance/env.sh
radiance_env

# The scenes: name, scene file, view file, frame of it, width, height, the
# ambient options both renderers get, and rpict's settings to measure
# ("|"-separated; each is added to the ambient options).
declare -A scene view frame width height ambient rpict_sets
scene[indirect]=scenes/checks/indirect.rad view[indirect]=scenes/checks/indirect.vf frame[indirect]=0
width[indirect]=128 height[indirect]=128
ambient[indirect]="-ab 2 -aa 0.2 -ar 256 -ad 1024 -as 256"
rpict_sets[indirect]="-aa 0.2|-aa 0.1"
scene[doorway]=scenes/doorway/doorway.rad view[doorway]=scenes/doorway/walk.vf frame[doorway]=0
width[doorway]=160 height[doorway]=120
ambient[doorway]="-ab 2 -aa .15 -ad 512 -as 128 -ar 64"
# rpict's default direct light makes the lamp one piece: hard shadows (docs/PIPELINE.md)
rpict_sets[doorway]="-aa .15|-aa .15 -dj 1 -ds 0.05"

if [[ -n ${EQ_QUICK:-} ]]; then
    grid_aa="0.2 0.4" grid_ad="512" grid_spp="16"
else
    grid_aa="0.1 0.15 0.2 0.3 0.4 0.5 0.6" grid_ad="256 512 1024" grid_spp="4 16"
fi

bench_scene() {
    local name=$1 base="$out/$1"
    local w=${width[$name]} h=${height[$name]} amb=${ambient[$name]}
    local common=(-vf "${view[$name]}" --frame "${frame[$name]}" -x "$w" -y "$h" -q)
    echo
    echo "### $name (${scene[$name]}, ${w}x${h}, $amb)"
    echo
    # the reference: -aa 0 (brute force), twice
    local ab
    ab=$(awk '{for (i = 1; i < NF; i++) if ($i == "-ab") print $(i + 1)}' <<<"$amb")
    [[ -f $base.ref.json ]] ||
        "$icgrid" render "${common[@]}" -ab "$ab" -aa 0 --spp "$ref_spp" -o "$base.ref.exr" \
            --stats "$base.ref.json" "${scene[$name]}"
    [[ -f $base.refb.exr ]] ||
        "$icgrid" render "${common[@]}" -ab "$ab" -aa 0 --spp "$ref_spp" --seed 1 -o "$base.refb.exr" "${scene[$name]}"
    local noise
    noise=$(bench_raw_error "$base.refb.exr" "$base.ref.exr")
    # the picture's size as icgrid made it (the view's aspect may shorten one side): rpict gets it with -pa 0
    w=$(awk -F'[:,]' '/"width"/ {print $2 + 0}' "$base.ref.json")
    h=$(awk -F'[:,]' '/"height"/ {print $2 + 0}' "$base.ref.json")
    echo "reference: icgrid -ab $ab -aa 0 --spp $ref_spp, twice; relative RMSE between the two $noise"
    echo
    # rpict, one core
    local dir file viewopts
    dir=$(cd "$(dirname "${scene[$name]}")" && pwd)
    file=$(basename "${scene[$name]}")
    (cd "$dir" && oconv -f "$file") >"$base.oct"
    viewopts=$(sed -n "$((${frame[$name]} + 1))p" "${view[$name]}")
    local rp_t=() rp_e=() rp_name=()
    local IFS_old=$IFS set
    IFS='|' read -r -a sets <<<"${rpict_sets[$name]}"
    IFS=$IFS_old
    echo "| renderer | options | seconds (1 core) | rel. RMSE |"
    echo "|---|---|---|---|"
    local i=0 scale
    for set in "${sets[@]}"; do
      for scale in 4 2; do
        local t0 t1 e
        t0=$(bench_now)
        # shellcheck disable=SC2086
        rpict $viewopts -pa 0 -x $((scale * w)) -y $((scale * h)) -ps 1 $amb $set -lw 0 -lr 8 "$base.oct" |
            pfilt -1 -pa 0 -x "$w" -y "$h" >"$base.rp$i.hdr"
        t1=$(bench_now)
        pvalue -h -H -df -o "$base.rp$i.hdr" >"$base.rp$i.raw"
        e=$(bench_error "$base.ref.exr" "$base.rp$i.raw" "$noise")
        rp_t+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')")
        rp_e+=("$e")
        rp_name+=("$amb $set (${scale}x)")
        echo "| rpict | $amb $set -lw 0 (${scale}x size, pfilt) | ${rp_t[-1]} | $e |"
        i=$((i + 1))
      done
    done
    # icgrid, one core, over the grid
    local ic_t=() ic_e=() ic_name=() aa ad spp
    for spp in $grid_spp; do
        for ad in $grid_ad; do
            for aa in $grid_aa; do
                local tag="aa${aa}_ad${ad}_spp$spp" t e
                # shellcheck disable=SC2086
                "$icgrid" render "${common[@]}" -n 1 $amb -aa "$aa" -ad "$ad" -as $((ad / 4)) --spp "$spp" \
                    -o "$base.$tag.exr" --stats "$base.$tag.json" "${scene[$name]}"
                t=$(bench_render_seconds "$base.$tag.json")
                e=$(bench_error "$base.ref.exr" "$base.$tag.exr" "$noise")
                ic_t+=("$t")
                ic_e+=("$e")
                ic_name+=("-aa $aa -ad $ad -as $((ad / 4)) --spp $spp")
                echo "| icgrid -n 1 | -aa $aa -ad $ad -as $((ad / 4)) --spp $spp | $t | $e |"
            done
        done
    done
    echo
    echo "At equal error: for each rpict point, the cheapest icgrid point whose error is no larger:"
    echo
    echo "| rpict | rpict s | rpict error | cheapest icgrid | icgrid s | icgrid error | speed-up per core |"
    echo "|---|---|---|---|---|---|---|"
    for i in "${!rp_t[@]}"; do
        local best=-1 j
        for j in "${!ic_t[@]}"; do
            if awk -v e="${ic_e[$j]}" -v r="${rp_e[$i]}" 'BEGIN { exit !(e <= r) }'; then
                if ((best < 0)) || awk -v a="${ic_t[$j]}" -v b="${ic_t[$best]}" 'BEGIN { exit !(a < b) }'; then
                    best=$j
                fi
            fi
        done
        if ((best < 0)); then
            echo "| ${rp_name[$i]} | ${rp_t[$i]} | ${rp_e[$i]} | none of the grid | | | |"
        else
            awk -v n="${rp_name[$i]}" -v rt="${rp_t[$i]}" -v re="${rp_e[$i]}" -v c="${ic_name[$best]}" \
                -v it="${ic_t[$best]}" -v ie="${ic_e[$best]}" \
                'BEGIN { printf "| %s | %s | %s | %s | %.3f | %s | **%.1fx** |\n", n, rt, re, c, it, ie, rt / it }'
        fi
    done
}

echo "## bench/equal_error ($(date -u +%Y-%m-%d), $(nproc) cores, $(rpict -version 2>&1 | head -1))"
for name in ${EQ_SCENES:-indirect doorway}; do
    bench_scene "$name"
done
