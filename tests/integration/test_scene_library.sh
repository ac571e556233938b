#!/usr/bin/env bash
# The walk-through scenes (scenes/corridor, scenes/gallery, scenes/temple):
#
#  1. corridor.rad, gallery.rad and temple_coarse.rad each render with their
#     folder's default.vf at 160x120, -ab 1, exit 0 and write an OpenEXR file
#     whose mean luminance is finite and clearly above zero, both over the
#     whole image and over the pixels not brighter than 1 (imgcmp --clamp 1
#     leaves out saturated windows and sun patches).  The second figure is the
#     one a broken ambient calculation fails: those scenes' views are lit
#     mostly indirectly, and at -ab 0 it is 0 for the corridor and 1.5e-4 for
#     the gallery, against 0.04 and 0.18 at -ab 1.
#  2. the triangle counts of --stats: temple_coarse between 5e4 and 2e5; and,
#     when scenes/temple/generated exists, the full temple between 5e5 and
#     2e6 (loaded and rendered at 8x8, -ab 0).
#  3. each *.keys.vf holds 5 to 10 key views; where `icgrid path` exists, the
#     path through them misses the scene's geometry (`icgrid path --check`).
#
# Run from the repository root after `make scenes`, with ICGRID set to the
# icgrid executable and TOOLS to the folder holding imgcmp (build/tools).
set -euo pipefail

: "${ICGRID:?set ICGRID to the icgrid executable}"
: "${TOOLS:?set TOOLS to the folder of the test tools (build/tools)}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-library.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

fail=0
failed() {
    echo "FAIL $*"
    fail=$((fail + 1))
}

# a floating-point comparison awk can make: is_above VALUE MIN (false for nan, inf)
is_above() {
    awk -v v="$1" -v min="$2" 'BEGIN { exit !(v == v + 0 && v > min && v < 1e30) }'
}

# triangles FILE.json: the "triangles" count of a --stats file
triangles() {
    sed -n 's/^ *"triangles": *\([0-9]*\),*$/\1/p' "$1"
}

if [[ ! -d scenes/temple/generated/coarse ]]; then
    echo "FAIL scenes/temple/generated/coarse is missing: run 'make scenes' first"
    exit 1
fi

# ---- 1. renders -------------------------------------------------------------
for scene in scenes/corridor/corridor.rad scenes/gallery/gallery.rad scenes/temple/temple_coarse.rad; do
    dir=${scene%/*}
    name=${scene##*/}
    name=${name%.rad}
    out=$tmp/$name.exr
    status=0
    "$ICGRID" render -vf "$dir/default.vf" -x 160 -y 120 -ab 1 -aa 0.2 --spp 1 -q \
        --stats "$tmp/$name.json" -o "$out" "$scene" 2>"$tmp/stderr" || status=$?
    if [[ $status -ne 0 ]]; then
        failed "$scene: exit status $status"
        sed 's/^/  | /' "$tmp/stderr"
        continue
    fi
    if [[ -s $tmp/stderr ]]; then
        failed "$scene: messages on stderr"
        sed 's/^/  | /' "$tmp/stderr"
    fi
    if [[ ! -s $out ]]; then
        failed "$scene: no output file $out"
        continue
    fi
    all=$("$TOOLS/imgcmp" "$out" "$out" | awk '{ print $2 }')
    dim=$("$TOOLS/imgcmp" --clamp 1 "$out" "$out" | awk '{ print $2 }')
    if ! is_above "$all" 0.004; then
        failed "$scene: mean luminance $all (expected a finite value above 0.004: black or broken image)"
    elif ! is_above "$dim" 0.004; then
        failed "$scene: mean luminance of the pixels not brighter than 1 is $dim (expected above 0.004:" \
            "no indirect light?)"
    else
        echo "ok   $scene (mean luminance $all, $dim without saturated pixels)"
    fi
done

# ---- 2. triangle counts -------------------------------------------------------
# check_triangles NAME JSON MIN MAX
check_triangles() {
    local n
    n=$(triangles "$2")
    if [[ -z $n ]]; then
        failed "$1: no triangle count in $2"
    elif ((n < $3 || n > $4)); then
        failed "$1: $n triangles, expected between $3 and $4"
    else
        echo "ok   $1: $n triangles"
    fi
}
if [[ -f $tmp/temple_coarse.json ]]; then
    check_triangles temple_coarse "$tmp/temple_coarse.json" 50000 200000
fi
if [[ -d scenes/temple/generated ]]; then
    status=0
    "$ICGRID" render -vf scenes/temple/default.vf -x 8 -y 8 -ab 0 -q --stats "$tmp/temple.json" \
        -o "$tmp/temple.exr" scenes/temple/temple.rad 2>"$tmp/stderr" || status=$?
    if [[ $status -ne 0 ]]; then
        failed "scenes/temple/temple.rad: exit status $status (run 'make scenes'?)"
        sed 's/^/  | /' "$tmp/stderr"
    else
        check_triangles temple "$tmp/temple.json" 500000 2000000
    fi
fi

# ---- 3. key views -------------------------------------------------------------
has_path=0
if "$ICGRID" path --help >/dev/null 2>&1; then
    has_path=1
fi
for keys in scenes/corridor/walk.keys.vf scenes/gallery/walk.keys.vf scenes/temple/walk.keys.vf \
    scenes/temple/rotate.keys.vf; do
    dir=${keys%/*}
    scene=$dir/${dir##*/}.rad
    [[ $dir == scenes/temple ]] && scene=scenes/temple/temple_coarse.rad
    if [[ ! -f $keys ]]; then
        failed "$keys is missing"
        continue
    fi
    lines=$(grep -c . "$keys")
    if ((lines < 5 || lines > 10)); then
        failed "$keys: $lines key views, expected 5 to 10"
        continue
    fi
    if ((has_path)); then
        status=0
        { "$ICGRID" path --frames 100 -o "$tmp/path.vf" "$keys" &&
            "$ICGRID" path --check "$tmp/path.vf" "$scene"; } >"$tmp/stdout" 2>&1 || status=$?
        if [[ $status -ne 0 ]]; then
            failed "$keys: the camera path through these keys hits $scene (or cannot be made)"
            sed 's/^/  | /' "$tmp/stdout"
            continue
        fi
    fi
    echo "ok   $keys ($lines key views)"
done

[[ $fail -eq 0 ]]
