#!/usr/bin/env bash
# icgrid path: writes a path from key views (to a file or standard output),
# refuses bad input with exit status 2, and --check finds a path that passes
# through a wall (exit 1) and passes one that does not.  Then every scene's
# committed walk-through path is what scenes/gen/paths.sh makes from its key
# views, and misses the scene's geometry.
set -euo pipefail

: "${ICGRID:?set ICGRID to the icgrid executable}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-path.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail=0
# shellcheck source=tests/integration/check.sh
. "$(dirname "${BASH_SOURCE[0]}")/check.sh"

cat >"$tmp/keys.vf" <<'EOF'
# a walk along a room with a wall across x = 5 that has a door at y in [1, 2]
-vtv -vp 1 1.5 1.5 -vd 1 0 0 -vu 0 0 1 -vh 60 -vv 45
-vtv -vp 4 1.5 1.5 -vd 1 0 0 -vu 0 0 1 -vh 60 -vv 45
-vtv -vp 6 1.5 1.5 -vd 1 0.2 0 -vu 0 0 1 -vh 60 -vv 45
-vtv -vp 8 2 1.5 -vd 1 0.2 0 -vu 0 0 1 -vh 60 -vv 45
EOF
cat >"$tmp/room.rad" <<'EOF'
void plastic white 0 0 5 .7 .7 .7 0 0
white polygon wall_left 0 0 12  5 0 0  5 1 0  5 1 3  5 0 3
white polygon wall_right 0 0 12  5 2 0  5 4 0  5 4 3  5 2 3
white polygon lintel 0 0 12  5 1 2.2  5 2 2.2  5 2 3  5 1 3
EOF
sed 's/-vp 6 1.5 1.5/-vp 6 0.5 1.5/' "$tmp/keys.vf" >"$tmp/through.vf"

check "path to a file" 0 "" "$ICGRID" path --frames 30 -o "$tmp/walk.vf" "$tmp/keys.vf"
if [[ $(grep -c -- '-vp' "$tmp/walk.vf") -ne 30 ]]; then
    echo "FAIL path to a file: $(wc -l <"$tmp/walk.vf") lines, expected 30"
    fail=$((fail + 1))
fi
check "path to standard output" 0 "-vtv -vp 1 1.5 1.5 -vd 1 0 0" "$ICGRID" path --speed 0.5 "$tmp/keys.vf"
check "path through the door" 0 "ok" "$ICGRID" path --check "$tmp/walk.vf" "$tmp/room.rad"
"$ICGRID" path --frames 30 -o "$tmp/bad.vf" "$tmp/through.vf"
check "path through the wall" 1 "passes through white" "$ICGRID" path --check "$tmp/bad.vf" "$tmp/room.rad"
check "a rendered frame of the path" 0 "" "$ICGRID" render -vf "$tmp/walk.vf" --frame 29 -x 8 -y 8 -q \
    -o "$tmp/f.exr" "$tmp/room.rad"

check "no frame count" 2 "give one of --frames N and --speed V" "$ICGRID" path "$tmp/keys.vf"
check "both counts" 2 "give one of --frames N and --speed V" "$ICGRID" path --frames 3 --speed 1 "$tmp/keys.vf"
check "one frame" 2 "--frames: '1' is not a whole number from 2" "$ICGRID" path --frames 1 "$tmp/keys.vf"
check "bad speed" 2 "--speed: 'fast' is not a number" "$ICGRID" path --speed fast "$tmp/keys.vf"
check "missing file" 2 "cannot open view file" "$ICGRID" path --frames 3 "$tmp/none.vf"
check "unknown option" 2 "unknown option '--fps'" "$ICGRID" path --fps 3 "$tmp/keys.vf"
head -2 "$tmp/keys.vf" | sed -n 2p >"$tmp/one.vf"
check "one key view" 2 "at least 2 key views, got 1" "$ICGRID" path --frames 3 "$tmp/one.vf"
printf -- '-vp 0 0 0 -vd 1 0 0\n-vp 0 0 0 -vd 1 0 0\n' >"$tmp/same.vf"
check "two equal keys" 2 "same.vf: key views 1 and 2 are at the same place" "$ICGRID" path --frames 3 "$tmp/same.vf"
printf -- '-vp 0 0 0 -vd 1 0 0\n-vp 0 0 0 -vq 1 0 0\n' >"$tmp/junk.vf"
check "not a view option" 2 "junk.vf:2: view option -vq is not supported" "$ICGRID" path --frames 3 "$tmp/junk.vf"
check "check without scene" 2 "--check needs a path and the scene files" "$ICGRID" path --check "$tmp/walk.vf"
check "unwritable output" 2 "-o $tmp/no/such/dir/p.vf: cannot write into" "$ICGRID" path --frames 3 -o "$tmp/no/such/dir/p.vf" "$tmp/keys.vf"

# the scenes' paths: committed files equal what the tool makes, and miss walls
scenes/gen/paths.sh "$tmp/paths"
count=0
while read -r rel scene kind; do
    made=$tmp/paths/$rel
    count=$((count + 1))
    if ! cmp -s "$made" "scenes/$rel"; then
        echo "FAIL scenes/$rel differs from what scenes/gen/paths.sh makes (rerun it)"
        fail=$((fail + 1))
    fi
    frames=$(grep -c -- '-vp' "$made")
    if [[ $kind == walk && $frames -lt 120 ]]; then
        echo "FAIL scenes/$rel has $frames frames, at least 120 wanted for a walk-through"
        fail=$((fail + 1))
    fi
    check "scenes/$rel misses $scene" 0 "ok" "$ICGRID" path --check "$made" "$scene"
done < <(scenes/gen/paths.sh --list)
if [[ $count -eq 0 ]]; then
    echo "FAIL scenes/gen/paths.sh made no paths"
    fail=$((fail + 1))
fi
[[ $fail -eq 0 ]]
