#!/usr/bin/env bash
# flicker.sh WALK: a flicker regression test, run by
# tests/integration/test_flicker_WALK.sh (one script a walk, so each has the
# runner's time limit to itself). It renders one tiny walk (the table at the
# end) three ways and checks its flicker:
#
#   icgrid single pass     scripts/grid/pipeline --mode singlepass
#   icgrid two passes      scripts/grid/pipeline --mode twopass
#   Radiance, shared       scripts/radiance/walk.sh --mode shared (rpict, one
#                          ambient file for the frames in sequence, as ranimate)
#
# and measures the flicker index (icgrid bfm: per 8 x 8 tile the second
# temporal difference of its mean luminance; the 95th percentile over tiles
# and frames). It fails, naming the worst frames and the values, when
#
#   - the two-pass index is above 0.5 x the single-pass one (the point of the
#     two-pass approach), or above 1.2 x Radiance's shared-ambient one;
#   - the two-pass or single-pass index is above 1.25 x its value in
#     tests/flicker/expected.txt (noise has come back).
#
# FLICKER_UPDATE=1 prints the lines to put in expected.txt instead of
# checking them; FLICKER_KEEP=DIR keeps the runs in DIR. Needs ICGRID and Radiance 6.0 (pyradiance:
# tests/radiance/env.sh).
set -euo pipefail
: "${ICGRID:?set ICGRID to the icgrid executable}"
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-flicker.XXXXXX")
# FLICKER_KEEP=DIR keeps the runs there (frames, bfm output) to look at
trap '[[ -z ${FLICKER_KEEP:-} ]] || cp -r "$tmp" "$FLICKER_KEEP"; rm -rf "$tmp"' EXIT

flicker_expected=tests/flicker/expected.txt

# The p95 flicker index of series $2 in bfm output $1.
flicker_p95() {
    awk -v s="$2" '$1 == "series" { cur = $2; sub(":", "", cur) }
        cur == s && $1 == "flicker" && $2 == "index" { print $8 }' "$1"
}

# The three frames of series $2 with the largest flicker index, from bfm's CSV $1.
worst_frames() {
    awk -F, -v s="$2" '$1 == s && $7 != "" { print $7, $2 }' "$1" | sort -g -r | head -n 3 |
        awk '{ printf "%sframe %d (%.3g)", n++ ? ", " : "", $2, $1 }'
}

# ratio A B within FACTOR: whether A <= FACTOR * B
at_most() {
    awk -v a="$1" -v f="$2" -v b="$3" 'BEGIN { exit !(a <= f * b) }'
}

expected_value() { # WALK SERIES
    awk -v w="$1" -v s="$2" '$1 == w && $2 == s { print $3 }' "$flicker_expected"
}

# flicker_walk NAME SCENE KEYS FRAMES KEYFRAMES [render options...]
flicker_walk() {
    local name=$1 scene=$2 keys=$3 frames=$4 keyframes=$5
    shift 5
    local dir=$tmp/$name size=(-x 64 -y 48)
    mkdir -p "$dir"
    "$ICGRID" path --frames "$frames" --turn-weight 1 -o "$dir/path.vf" "$keys"
    scripts/grid/pipeline --mode singlepass --jobs 2 --out "$dir/single" "${size[@]}" "$@" \
        "$dir/path.vf" "$scene" >"$dir/single.log" 2>&1 || {
        tail -n 20 "$dir/single.log"
        return 1
    }
    scripts/grid/pipeline --mode twopass --keyframes "$keyframes" --jobs 2 --out "$dir/two" "${size[@]}" "$@" \
        "$dir/path.vf" "$scene" >"$dir/two.log" 2>&1 || {
        tail -n 20 "$dir/two.log"
        return 1
    }
    scripts/radiance/walk.sh --mode shared -q --out "$dir/radiance" "${size[@]}" "$@" \
        "$dir/path.vf" "$scene" >"$dir/radiance.log" 2>&1 || {
        tail -n 20 "$dir/radiance.log"
        return 1
    }
    "$ICGRID" bfm --tiles 8 --series single="$dir/single/frames" --series two="$dir/two/frames" \
        --series radiance_shared="$dir/radiance/frames" --csv "$dir/bfm.csv" >"$dir/bfm.txt"
    local single two rad
    single=$(flicker_p95 "$dir/bfm.txt" single)
    two=$(flicker_p95 "$dir/bfm.txt" two)
    rad=$(flicker_p95 "$dir/bfm.txt" radiance_shared)
    echo "$name: flicker index p95: single pass $single, two passes $two, Radiance shared $rad"
    if [[ ${FLICKER_UPDATE:-0} == 1 ]]; then
        printf '%s single %s\n%s two %s\n' "$name" "$single" "$name" "$two"
        return 0
    fi
    local problems=0
    if ! at_most "$two" 0.5 "$single"; then
        echo "FAIL $name: two-pass flicker index $two is above 0.5 x the single pass's $single;" \
            "worst two-pass frames (mean index of their tiles): $(worst_frames "$dir/bfm.csv" two)"
        problems=$((problems + 1))
    fi
    if ! at_most "$two" 1.2 "$rad"; then
        echo "FAIL $name: two-pass flicker index $two is above 1.2 x Radiance's shared-ambient $rad;" \
            "worst two-pass frames (mean index of their tiles): $(worst_frames "$dir/bfm.csv" two)"
        problems=$((problems + 1))
    fi
    local series want got
    for series in single two; do
        want=$(expected_value "$name" "$series")
        got=$([[ $series == two ]] && echo "$two" || echo "$single")
        if [[ -z $want ]]; then
            echo "FAIL $name: no expected $series value in $flicker_expected"
            problems=$((problems + 1))
        elif ! at_most "$got" 1.25 "$want"; then
            echo "FAIL $name: $series flicker index $got is above 1.25 x the expected $want" \
                "($flicker_expected); worst frames (mean index of their tiles): $(worst_frames "$dir/bfm.csv" "$series")"
            problems=$((problems + 1))
        fi
    done
    return "$problems"
}

# The walks: 12 frames at 64x48, -ab 2, 3 keyframes.
ambient=(-ab 2 -aa 0.15 -ad 256 -as 64 -ar 64)
case ${1:-} in
    doorway) # past the doorway's penumbrae (scenes/doorway: a room lit only
        # through a doorway by a lamp in the next room)
        flicker_walk doorway scenes/doorway/doorway.rad scenes/doorway/walk.keys.vf 12 3 "${ambient[@]}" ;;
    glass) # the same through a glass screen (scenes/doorway/glass.rad: the back
        # wall's penumbrae seen through the pane, room A reflected in it), half
        # the doorway walk's length (1.2 cm a frame, as scenes/doorway/walk.vf):
        # at 2.4 cm a frame the camera's motion past the pane's edges alone was
        # a flicker index of 3.0e-3 (-ab 0), so that the two-pass frames, 0.7e-3
        # above it, sat at 0.49 to 0.52 x the single pass by that motion alone
        flicker_walk glass scenes/doorway/glass.rad tests/flicker/glass.keys.vf 12 3 "${ambient[@]}" ;;
    indirect) # through a room lit only indirectly (scenes/checks/indirect.rad: a
        # panel shining at the ceiling, a baffle hiding it)
        flicker_walk indirect scenes/checks/indirect.rad tests/flicker/indirect.keys.vf 12 3 "${ambient[@]}" ;;
    *)
        echo "usage: tests/flicker/flicker.sh doorway|glass|indirect" >&2
        exit 2
        ;;
esac
