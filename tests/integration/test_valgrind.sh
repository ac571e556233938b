#!/usr/bin/env bash
# timeout: 400
# Nothing leaks and no memory error happens under valgrind: a small render
# with every output, and two kinds of bad input; the metrics, on OpenEXR
# frames and Radiance pictures.
set -euo pipefail
cd "$(dirname "$0")/../.."
: "${ICGRID:?}"
# valgrind cannot run a sanitizer build; `make test` runs this on the plain one
if [ "${SANITIZED:-0}" = 1 ]; then
    exit 0
fi
command -v valgrind >/dev/null || { echo "test_valgrind: valgrind is not installed" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# shellcheck disable=SC2054  # the comma belongs to valgrind's option value
vg=(valgrind -q --leak-check=full --show-leak-kinds=definite,indirect --errors-for-leak-kinds=definite,indirect
    --error-exitcode=99)
"${vg[@]}" "$ICGRID" render -vf scenes/cornell/default.vf -x 12 -y 12 -ab 1 --spp 2 -q --aov depth,normal,albedo \
    -o "$out/a.exr" --png "$out/a.png" --stats "$out/a.json" scenes/cornell/cornell.rad
# meshes by both of assimp's ways: a soup (OBJ, its corners joined) and an indexed PLY
printf 'ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n-9 -9 -1\n9 -9 -1\n9 9 -1\n-9 9 -1\n3 0 1 2\n3 0 2 3\n' \
    >"$out/floor.ply"
printf 'void plastic clay 0 0 5 .6 .5 .4 0 0\nclay mesh pot 5 %s -s 0.5 -rx 90 0 0\nclay mesh floor 1 %s\n0\n0\n' \
    "$PWD/scenes/models/teapot.obj" "$out/floor.ply" >"$out/meshes.rad"
"${vg[@]}" "$ICGRID" render -vp 0 -6 2 -vd 0 1 -0.3 -x 8 -y 8 -ab 1 -ad 16 -as 0 -q -o "$out/m.exr" "$out/meshes.rad"
for bad in tests/bad/undefined_modifier.rad tests/bad/garbage.obj; do
    set +e
    "${vg[@]}" "$ICGRID" render -x 8 -y 8 -q -o "$out/b.exr" "$bad" 2>"$out/err"
    rc=$?
    set -e
    if [ "$rc" -ne 2 ]; then
        echo "test_valgrind: $bad: exit status $rc, expected 2" >&2
        cat "$out/err" >&2
        exit 1
    fi
done
# the path tool, the metrics (with every output) and a refused frame list
"${vg[@]}" "$ICGRID" path --frames 20 -o "$out/p_0001.vf" scenes/cornell/walk.keys.vf
"${vg[@]}" "$ICGRID" path --check "$out/p_0001.vf" scenes/cornell/cornell.rad >/dev/null
mkdir "$out/frames"
"$ICGRID" render -vf scenes/cornell/default.vf -x 12 -y 12 -ab 1 --seed 1 -q -o "$out/frames/frame_0001.exr" \
    scenes/cornell/cornell.rad
cp "$out/a.exr" "$out/frames/frame_0000.exr"
cp "$out/a.exr" "$out/frames/frame_0002.exr"
"${vg[@]}" "$ICGRID" bfm --tiles 4 --csv "$out/b.csv" --heatmap "$out/h.png" --plot "$out/p.png" --index \
    --series "one=$out/frames" --series "two=$out/frames/frame_*.exr" >/dev/null 2>&1
"${vg[@]}" "$ICGRID" diff --heatmap "$out/d.png" "$out/frames/frame_0000.exr" "$out/frames/frame_0001.exr" >/dev/null
# Radiance pictures: written, read as a frame among OpenEXR ones, and cut short
"${vg[@]}" "$ICGRID" render -vf scenes/cornell/default.vf -x 12 -y 12 -ab 1 --seed 2 -q -o "$out/frames/frame_0003.hdr" \
    scenes/cornell/cornell.rad
"${vg[@]}" "$ICGRID" bfm --series "mixed=$out/frames" >/dev/null
head -c 150 "$out/frames/frame_0003.hdr" >"$out/cut_0004.hdr"
for bad in "$out/p_0001.vf" "$out/cut_0004.hdr"; do
    set +e
    "${vg[@]}" "$ICGRID" bfm "$out/frames/frame_0000.exr" "$bad" 2>"$out/err"
    rc=$?
    set -e
    if [ "$rc" -ne 2 ]; then
        echo "test_valgrind: bfm of a non-image ($bad): exit status $rc, expected 2" >&2
        cat "$out/err" >&2
        exit 1
    fi
done
