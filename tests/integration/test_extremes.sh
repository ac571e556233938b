#!/usr/bin/env bash
# Numbers beyond what single-precision rays carry (issue 14, 4 and 9): each
# is refused with exit status 2 and a message saying what and where, never
# a crash inside Embree, a black picture or inf/nan printed as results:
# a view point at 2e18, clipping at 1e300, a path with a view point at
# 1e300 (keyframes, path), geometry pushed to 1e20 by !xform -s, an
# instance placed at 1e20; tests/bad/ has the scene-file cases (a light of
# 3.5e38, a polygon at 1e30, a sphere at 1e20).
# Needs ICGRID; run from anywhere.
set -euo pipefail
: "${ICGRID:?set ICGRID to the icgrid executable}"
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-extremes.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail=0
expect() { # NAME TEXT COMMAND...: exit status 2, TEXT on stderr, no stdout
    local name=$1 want=$2 status=0
    shift 2
    "$@" >"$tmp/stdout" 2>"$tmp/stderr" || status=$?
    if [[ $status -ne 2 ]] || ! grep -qF -- "$want" "$tmp/stderr" || [[ -s $tmp/stdout ]]; then
        echo "FAIL $name: exit status $status"
        sed 's/^/  | /' "$tmp/stderr" "$tmp/stdout"
        fail=$((fail + 1))
    else
        echo "ok   $name"
    fi
}
ball=$tmp/ball.rad
printf 'void plastic g 0 0 5 .5 .5 .5 0 0\ng sphere b 0 0 4 0 0 0 1\n' >"$ball"
render=("$ICGRID" render -x 8 -y 8 -q -o "$tmp/x.exr")
expect "view point at 2e18" "view -vp: 2e+18 is beyond" "${render[@]}" -vp 2e18 0 0 -vd -1 0 0 "$ball"
expect "fore clipping at 1e300" "view -vo: 1e+300 is beyond" "${render[@]}" -vp 0 -5 0 -vo 1e300 "$ball"
printf -- '-vp 1e300 0 0 -vd 1 0 0\n-vp 0 0 0 -vd 1 0 0\n' >"$tmp/huge.vf"
expect "keyframes of a path at 1e300" "huge.vf: view 1: view -vp: 1e+300 is beyond" \
    "$ICGRID" keyframes -n 2 "$tmp/huge.vf"
expect "a path through 1e300" "view -vp: 1e+300 is beyond" "$ICGRID" path --frames 4 "$tmp/huge.vf"
echo "!xform -s 1e20 $ball" >"$tmp/scaled.rad"
expect "geometry scaled to 1e20" "lies beyond the 1e+15 scene units" "${render[@]}" -vp 0 -5 0 "$tmp/scaled.rad"
echo "void mesh m 5 tests/data/radfile/tiny.rtm -t 1e20 0 0" >"$tmp/placed.rad"
printf '0\n0\n' >>"$tmp/placed.rad"
sed -i "s|tests/data/radfile/tiny.rtm|$PWD/tests/data/radfile/tiny.rtm|" "$tmp/placed.rad"
expect "a mesh placed at 1e20" "placed.rad:1: mesh m: a point at" "${render[@]}" -vp 0 -5 0 "$tmp/placed.rad"
[[ ! -e $tmp/x.exr ]] || { echo "FAIL an output was written"; fail=$((fail + 1)); }
((fail == 0)) && echo "test_extremes: ok"
((fail == 0))
