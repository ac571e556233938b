#!/usr/bin/env bash
# paths.sh: makes every scene's camera path from its key views with
# `icgrid path`, at the frame counts below (the committed scenes/*/*.vf paths
# are this script's output; tests/integration/test_path.sh checks that).
#   scenes/gen/paths.sh [OUTDIR]   write OUTDIR/FOLDER/PATH.vf (default: scenes/ itself)
#   scenes/gen/paths.sh --list     print "FOLDER/PATH.vf SCENE.rad KIND" for each path
# env: ICGRID (default bin/icgrid)
set -euo pipefail
cd "$(dirname "$0")/../.."
icgrid=${ICGRID:-bin/icgrid}

# kind: "walk" is a walk-through to look at (at least 120 frames, 5 s at
# 24 frames a second); "test" is a short walk the flicker tests render in full.
# folder   key views        path       frames  the scene it must miss  turn weight  kind
table="
cornell    walk.keys.vf     walk.vf    120     cornell.rad             0            walk
corridor   walk.keys.vf     walk.vf    240     corridor.rad            0            walk
gallery    walk.keys.vf     walk.vf    240     gallery.rad             0            walk
temple     walk.keys.vf     walk.vf    240     temple.rad              0            walk
temple     rotate.keys.vf   rotate.vf  180     temple.rad              0            walk
doorway    walk.keys.vf     walk.vf    24      doorway.rad             1            test
"

if [[ ${1:-} == --list ]]; then
    while read -r folder keys path frames scene _ kind; do
        [[ -n $folder && -f scenes/$folder/$keys ]] && echo "$folder/$path scenes/$folder/$scene $kind"
    done <<<"$table"
    exit 0
fi
out=${1:-scenes}
while read -r folder keys path frames scene turn _; do
    [[ -n $folder && -f scenes/$folder/$keys ]] || continue
    mkdir -p "$out/$folder"
    "$icgrid" path --frames "$frames" --turn-weight "$turn" -o "$out/$folder/$path" "scenes/$folder/$keys"
done <<<"$table"
