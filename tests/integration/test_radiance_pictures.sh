#!/usr/bin/env bash
# Radiance pictures as frames, against Radiance 6.0's own tools (pyradiance):
# icgrid render -o F.hdr writes a picture Radiance reads (pvalue) with the
# radiance of -o F.exr; icgrid reads rpict's pictures as pvalue does, also
# narrow ones (flat, without run lengths); icgrid diff and bfm take them, mixed
# with OpenEXR and from folders of .hdr and .pic; pfilt -e (EXPOSURE=) and
# ra_xyze (XYZE) change what is stored but not the radiance icgrid reads;
# a picture in another pixel order (pflip -v), an unknown output extension
# and --aov with a picture are refused with exit status 2.
set -euo pipefail
cd "$(dirname "$0")/../.."

: "${ICGRID:?set ICGRID to the icgrid executable}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-pictures.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail=0
# shellcheck source=tests/integration/check.sh
. tests/integration/check.sh
# shellcheck source=tests/radiance/env.sh
. tests/radiance/env.sh
radiance_env

scene=scenes/checks/sphere_disc.rad
view=scenes/checks/sphere_disc.vf
# the value of a line of icgrid diff's output ("mean" has two: field 3 is the reference's)
field() { awk -v k="$1" -v f="${2:-2}" '$1 == k { print $f }' "$tmp/out"; }
# fails the check when awk's condition on x is false
expect() {
    local what=$1 cond=$2 x=$3
    if ! awk -v x="$x" "BEGIN { exit !($cond) }"; then
        echo "FAIL $what: $x does not satisfy $cond"
        sed 's/^/  | /' "$tmp/out"
        fail=$((fail + 1))
    fi
}
small() { expect "$1" "x >= 0 && x < 0.01" "$(field relative_rmse)"; }
# the mean luminance of a picture as Radiance reads it, over icgrid's (from $tmp/out)
pvalue_ratio() {
    pvalue -h -H -o -d "$1" |
        awk -v ours="$(field mean)" '{ s += 0.2126 * $1 + 0.7152 * $2 + 0.0722 * $3; n++ } END { print s / n / ours }'
}

# rpict's picture of the scene, and icgrid's as a picture and as OpenEXR
(cd "$(dirname "$scene")" && oconv -f "$(basename "$scene")") >"$tmp/s.oct"
# shellcheck disable=SC2046  # the view line is a list of options
rpict $(grep -m1 -- -v "$view") -x 32 -y 32 -ab 1 -aa 0 -ad 128 -lw 0 "$tmp/s.oct" >"$tmp/rpict.hdr"
# one thread: with the cache on several, records (and so pixels) vary from run to run
icgrid=("$ICGRID" render -vf "$view" -x 32 -y 32 -ab 1 -ad 128 -n 1 -q)
"${icgrid[@]}" -o "$tmp/icgrid.hdr" "$scene"
"${icgrid[@]}" -o "$tmp/icgrid.exr" "$scene"

check "diff of icgrid's picture and OpenEXR" 0 "relative_rmse" "$ICGRID" diff "$tmp/icgrid.hdr" "$tmp/icgrid.exr"
small "icgrid's picture against its OpenEXR"
check "diff of rpict's picture and icgrid's" 0 "relative_rmse" "$ICGRID" diff "$tmp/rpict.hdr" "$tmp/icgrid.exr"
expect "rpict's mean luminance against icgrid's" "x > 0.9 && x < 1.1" \
    "$(awk '$1 == "mean" { print $2 / $3 }' "$tmp/out")"
expect "rpict against icgrid, relative RMSE" "x > 0 && x < 0.2" "$(field relative_rmse)"

# Radiance reads icgrid's picture as icgrid meant it, and icgrid reads
# narrow rpict pictures (written without run lengths) as Radiance does
check "diff of icgrid's picture with itself" 0 "psnr            inf" \
    "$ICGRID" diff "$tmp/icgrid.hdr" "$tmp/icgrid.hdr"
expect "pvalue's mean of icgrid's picture" "x > 0.999 && x < 1.001" "$(pvalue_ratio "$tmp/icgrid.hdr")"
for x in 5 12; do
    # shellcheck disable=SC2046
    rpict $(grep -m1 -- -v "$view") -x "$x" -y "$x" -ab 1 -aa 0 -ad 32 -lw 0 "$tmp/s.oct" >"$tmp/narrow.hdr"
    check "diff of a $x pixels wide rpict picture" 0 "pixels          $((x * x))" \
        "$ICGRID" diff "$tmp/narrow.hdr" "$tmp/narrow.hdr"
    expect "pvalue's mean of a $x pixels wide rpict picture" "x > 0.999 && x < 1.001" "$(pvalue_ratio "$tmp/narrow.hdr")"
done

# EXPOSURE=: pfilt -e 2 doubles what is stored, -e 0.37 rounds it anew
for e in 2 0.37; do
    pfilt -1 -e "$e" "$tmp/rpict.hdr" >"$tmp/exposed.hdr"
    grep -aq "^EXPOSURE=" "$tmp/exposed.hdr" || { echo "FAIL pfilt -e $e wrote no EXPOSURE="; fail=$((fail + 1)); }
    check "diff after pfilt -e $e" 0 "relative_rmse" "$ICGRID" diff "$tmp/exposed.hdr" "$tmp/rpict.hdr"
    small "pfilt -1 -e $e against the original"
    expect "pfilt -1 -e $e: mean against the original's" "x > 0.995 && x < 1.005" \
        "$(awk '$1 == "mean" { print $2 / $3 }' "$tmp/out")"
done
# XYZE, with ra_xyze's EXPOSURE=1/179 (rpict -pXYZ stores Y in cd/m^2)
ra_xyze "$tmp/rpict.hdr" "$tmp/xyze.hdr"
grep -aq "^FORMAT=32-bit_rle_xyze" "$tmp/xyze.hdr" || { echo "FAIL ra_xyze wrote no XYZE"; fail=$((fail + 1)); }
check "diff of an XYZE picture" 0 "relative_rmse" "$ICGRID" diff "$tmp/xyze.hdr" "$tmp/rpict.hdr"
small "ra_xyze's XYZE against the RGBE it came from"

# bfm: a folder of .hdr frames and rpict's as a .pic, against the same
# frames as OpenEXR followed by rpict's picture as a .hdr
mkdir "$tmp/hdr" "$tmp/exr"
for t in 0 1 2; do
    "${icgrid[@]}" --seed "$t" -o "$tmp/hdr/frame_000$t.hdr" "$scene"
    "${icgrid[@]}" --seed "$t" -o "$tmp/exr/frame_000$t.exr" "$scene"
done
cp "$tmp/rpict.hdr" "$tmp/hdr/frame_0003.pic"
cp "$tmp/rpict.hdr" "$tmp/rpict_0003.hdr"
check "bfm over a folder of pictures" 0 "series hdr: 4 frames" \
    "$ICGRID" bfm --csv "$tmp/hdr.csv" --series "hdr=$tmp/hdr"
check "bfm over OpenEXR frames and a picture" 0 "BFM            mean" \
    "$ICGRID" bfm --csv "$tmp/exr.csv" "$tmp"/exr/frame_000{0,1,2}.exr "$tmp/rpict_0003.hdr"
if ! paste -d, "$tmp/hdr.csv" "$tmp/exr.csv" |
    awk -F, 'NR > 1 { r = $4 / $11; if (r < 0.995 || r > 1.005) bad = 1 } END { exit bad }'; then
    echo "FAIL bfm: B_t of the pictures and of the OpenEXR frames differ by more than 0.5%"
    paste -d, "$tmp/hdr.csv" "$tmp/exr.csv" | sed 's/^/  | /'
    fail=$((fail + 1))
fi
check "bfm with a picture as the mask" 0 "mask" \
    "$ICGRID" bfm --mask "$tmp/rpict.hdr" "$tmp"/hdr/frame_000{0,1}.hdr

# prepass writes its -o the same way
"$ICGRID" prepass -vf "$view" -x 16 -y 16 -ab 1 -aa 0.2 -ad 32 -as 8 -q --cache-out "$tmp/shard.icc" \
    -o "$tmp/prepass.pic" "$scene"
check "prepass -o F.pic is a picture" 0 "" getinfo "$tmp/prepass.pic"
grep -aq "^-Y 16 +X 16$" "$tmp/prepass.pic" || { echo "FAIL prepass -o F.pic: no -Y 16 +X 16 line"; fail=$((fail + 1)); }

# refusals, with nothing written
pflip -v "$tmp/rpict.hdr" "$tmp/flipped.hdr"
check "a picture in another pixel order" 2 "pixel order '+Y" "$ICGRID" diff "$tmp/flipped.hdr" "$tmp/rpict.hdr"
check "an unknown output extension" 2 "name it .exr (OpenEXR) or .hdr or .pic" "${icgrid[@]}" -o "$tmp/x.tif" "$scene"
check "--aov with a picture" 2 "holds RGB only" "${icgrid[@]}" --aov depth -o "$tmp/x.hdr" "$scene"
if compgen -G "$tmp/x.*" >/dev/null; then
    echo "FAIL refused renders left files: $(echo "$tmp"/x.*)"
    fail=$((fail + 1))
fi
head -c 2000 "$tmp/rpict.hdr" >"$tmp/cut.hdr"
check "a truncated rpict picture" 2 "truncated" "$ICGRID" diff "$tmp/cut.hdr" "$tmp/rpict.hdr"
[[ $fail -eq 0 ]]
