#!/usr/bin/env bash
# timeout: 300
# Rays start off their surfaces by an offset that does not depend on the
# scene's extent (issue 14, 5): a room lit by a lamp looks the same
#  1. with one small polygon 10^6 m away (the offset was 10^-5 of the
#     scene's extent: 10 m, and the picture black);
#  2. with its 10 m floor replaced by one of 2 x 10^6 m;
#  3. moved 10^4 m from the origin, as a whole.
# Each within 2% of the plain room's mean (the same noise: same samples).
# Needs ICGRID and TOOLS (imgcmp).
set -euo pipefail
: "${ICGRID:?set ICGRID to the icgrid executable}"
TOOLS=${TOOLS:-build/tools}
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-far.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() {
    echo "FAIL: $*" >&2
    exit 1
}

room() { # FLOOR-HALF-SIZE: a floor, two walls, a lamp
    cat <<RAD
void plastic grey 0 0 5 .5 .5 .5 0 0
void plastic red 0 0 5 .6 .2 .2 0 0
void light lamp 0 0 3 40 40 40
lamp sphere bulb 0 0 4 0 0 2.5 0.1
grey polygon floor 0 0 12 -$1 -$1 0  $1 -$1 0  $1 $1 0  -$1 $1 0
red polygon back 0 0 12 -5 5 0  5 5 0  5 5 3  -5 5 3
grey polygon side 0 0 12 -5 -5 0  -5 5 0  -5 5 3  -5 -5 3
RAD
}
room 5 >"$tmp/room.rad"
{ room 5; echo "grey polygon speck 0 0 9 1e6 1e6 0  1.0001e6 1e6 0  1e6 1.0001e6 0"; } >"$tmp/speck.rad"
room 1e6 >"$tmp/huge.rad"
echo '!xform -t 1e4 -1e4 0 room.rad' >"$tmp/moved.rad"
view=(-vp 0 -4 1.5 -vd 0 1 -0.2 -vh 70 -vv 55)
moved=(-vp 1e4 -10004 1.5 -vd 0 1 -0.2 -vh 70 -vv 55)
render() { # NAME VIEW...
    local name=$1
    shift
    "$ICGRID" render "$@" -x 32 -y 24 --spp 4 -ab 1 -aa 0 -ad 64 -n 2 -q -o "$tmp/$name.exr" "$tmp/$name.rad"
}
render room "${view[@]}"
render speck "${view[@]}"
render huge "${view[@]}"
render moved "${moved[@]}"
for name in speck huge moved; do
    line=$("$TOOLS/imgcmp" "$tmp/$name.exr" "$tmp/room.exr")
    ratio=$(awk '{ for (i = 1; i < NF; i++) if ($i == "ratio") print $(i + 1) }' <<<"$line")
    echo "$name: $line"
    awk -v r="$ratio" 'BEGIN { exit !(r > 0.98 && r < 1.02) }' || fail "$name: mean $ratio of the plain room's"
done
echo "test_far_geometry: ok"
