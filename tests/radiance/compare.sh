#!/usr/bin/env bash
# Renders one scene with icgrid (-aa 0, brute force) and with Radiance 6.0's
# rpict (-aa 0 -lw 0, the pyradiance build) at the same size and view, and
# prints: scene, mean luminance of both, their ratio, the per-pixel relative
# RMSE, and both times.
#
# rpict takes one jittered sample a pixel; it renders at 4x the size and
# pfilt box-filters it down, so both images are pixel averages of the same
# grid (-pa 0 on both sides: exactly SIZE x SIZE pixels).
#
# usage: compare.sh SCENE.rad VIEW.vf SIZE AB AD SPP OUTDIR
# env:   ICGRID (bin/icgrid), TOOLS (folder with imgcmp), OPTIONS (more options
#        of Radiance's meaning for both renderers, e.g. "-dr 0")
set -euo pipefail

scene=$1 view=$2 size=$3 ab=$4 ad=$5 spp=$6 out=$7
: "${ICGRID:?set ICGRID to bin/icgrid}" "${TOOLS:?set TOOLS to the folder of imgcmp}"

# shellcheck source=tests/radiance/env.sh
. "$(dirname "$0")/env.sh"

main() {
    radiance_env
    mkdir -p "$out"
    local name dir base t0 t1 t2
    name=$(basename "$scene" .rad)
    dir=$(cd "$(dirname "$scene")" && pwd)
    # rpict finds data files, pictures and .cal files from where it runs and
    # on RAYPATH; icgrid looks next to the scene file first
    export RAYPATH="$dir:$RAYPATH"
    base=$(basename "$scene")
    local viewopts
    viewopts=$(grep -m1 -- '-v' "$view")
    # oconv runs !xform lines itself, relative to the scene's folder, as
    # icgrid resolves them; both see exactly the same scene
    (cd "$dir" && oconv -f "$base") > "$out/$name.oct"
    t0=$(date +%s.%N)
    # shellcheck disable=SC2086  # the view line is a list of options
    rpict $viewopts -pa 0 -x $((4 * size)) -y $((4 * size)) -ps 1 -pj 0.67 -aa 0 -ab "$ab" -ad "$ad" -as 0 -lw 0 -lr 8 \
        -dt 0 -dc 1 -ds 0.05 -dj 1 ${OPTIONS:-} "$out/$name.oct" | pfilt -1 -pa 0 -x "$size" -y "$size" > "$out/$name.hdr"
    t1=$(date +%s.%N)
    pvalue -h -H -df -o "$out/$name.hdr" > "$out/$name.raw"
    "$ICGRID" render -vf "$view" -pa 0 -x "$size" -y "$size" -aa 0 -ab "$ab" --spp "$spp" -lr 8 -q ${OPTIONS:-} \
        -o "$out/$name.exr" "$scene"
    t2=$(date +%s.%N)
    local cmp
    cmp=$("$TOOLS/imgcmp" "$out/$name.exr" "$out/$name.raw")
    awk -v n="$name" -v c="$cmp" -v t0="$t0" -v t1="$t1" -v t2="$t2" \
        'BEGIN { printf "%s %s rpict_s %.2f icgrid_s %.2f\n", n, c, t1 - t0, t2 - t1 }'
}

main "$@"
