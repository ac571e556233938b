#!/usr/bin/env bash
# icgrid bfm and icgrid diff on rendered frames: summaries, CSV, plots and
# heat maps are written (PNG files), frames given out of order are taken in
# frame order, series come from folders and globs, and bad input (frames of
# two sizes, a file that is not OpenEXR, one frame, a region outside the
# image) is refused with exit status 2 and a message.
set -euo pipefail

: "${ICGRID:?set ICGRID to the icgrid executable}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-metrics.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail=0
# shellcheck source=tests/integration/check.sh
. "$(dirname "${BASH_SOURCE[0]}")/check.sh"
is_png() {
    if [[ ! -s $1 || $(od -An -tx1 -N4 "$1" | tr -d ' \n') != 89504e47 ]]; then
        echo "FAIL $2: $1 is not a PNG file"
        fail=$((fail + 1))
    fi
}

# four noisy frames of one view (brute force, a different seed each)
mkdir -p "$tmp/a" "$tmp/b"
for t in 0 1 2 3; do
    "$ICGRID" render -vf scenes/checks/sun.vf -x 24 -y 24 -ab 1 --seed "$t" -q \
        -o "$tmp/a/frame_000$t.exr" scenes/checks/sun.rad
    cp "$tmp/a/frame_000$t.exr" "$tmp/b/frame_000$t.exr"
done
f=("$tmp"/a/frame_000{0,1,2,3}.exr)

check "bfm summary" 0 "flicker index  mean" "$ICGRID" bfm "${f[@]}"
grep -q "BFM            mean" "$tmp/out" || { echo "FAIL bfm summary: no BFM line"; fail=$((fail + 1)); }
cp "$tmp/out" "$tmp/in_order"
check "frames out of order" 0 "" "$ICGRID" bfm "${f[2]}" "${f[0]}" "${f[3]}" "${f[1]}"
if ! diff -q <(grep -v '^series' "$tmp/in_order") <(grep -v '^series' "$tmp/out") >/dev/null; then
    echo "FAIL frames out of order: the figures differ from those in frame order"
    fail=$((fail + 1))
fi
check "csv, tiles, heat map, index" 0 "flicker index of series frames" \
    "$ICGRID" bfm --tiles 8 --csv "$tmp/bfm.csv" --heatmap "$tmp/tiles.png" --index "${f[@]}"
if [[ $(wc -l <"$tmp/bfm.csv") -ne 5 ]] || ! head -1 "$tmp/bfm.csv" | grep -q '^series,frame,file,brightness,bfm'; then
    echo "FAIL csv: expected a header and 4 rows"
    sed 's/^/  | /' "$tmp/bfm.csv"
    fail=$((fail + 1))
fi
is_png "$tmp/tiles.png" "bfm --heatmap"
check "two series and a plot" 0 "series b:" \
    "$ICGRID" bfm --series "a=$tmp/a" --series "b=$tmp/b/frame_*.exr" --plot "$tmp/bfm.png" --heatmap "$tmp/h.png"
is_png "$tmp/bfm.png" "bfm --plot"
is_png "$tmp/h-a.png" "bfm --heatmap of series a"
check "region" 0 "region 0 0 12 12" "$ICGRID" bfm --region 0 0 12 12 "${f[@]}"

"$ICGRID" render -vf scenes/checks/sun.vf -x 16 -y 16 -ab 1 -q -o "$tmp/small_0004.exr" scenes/checks/sun.rad
echo "not an image" >"$tmp/junk_0005.exr"
check "two sizes" 2 "frames must have one size" "$ICGRID" bfm "${f[@]}" "$tmp/small_0004.exr"
check "not OpenEXR" 2 "junk_0005.exr" "$ICGRID" bfm "${f[@]}" "$tmp/junk_0005.exr"
check "one frame" 2 "has 1 frame: BFM needs at least 2" "$ICGRID" bfm "${f[0]}"
check "region outside" 2 "is not inside the 24x18 image" "$ICGRID" bfm --region 0 0 25 24 "${f[@]}"
check "no frames" 2 "no frames given" "$ICGRID" bfm
check "empty series" 2 "--series c: " "$ICGRID" bfm --series "c=$tmp/none/*.exr"
check "bad tiles" 2 "--tiles: '0' is not a tile size" "$ICGRID" bfm --tiles 0 "${f[@]}"

check "diff of equal images" 0 "psnr            inf" "$ICGRID" diff "${f[0]}" "$tmp/b/frame_0000.exr"
check "diff of two frames" 0 "relative_rmse" "$ICGRID" diff --heatmap "$tmp/d.png" "${f[0]}" "${f[1]}"
is_png "$tmp/d.png" "diff --heatmap"
check "diff in a region" 0 "pixels          16" "$ICGRID" diff --region 0 0 4 4 "${f[0]}" "${f[1]}"
check "diff of two sizes" 2 "images must have one size" "$ICGRID" diff "${f[0]}" "$tmp/small_0004.exr"
check "diff of a missing file" 2 "none.exr" "$ICGRID" diff "${f[0]}" "$tmp/none.exr"
check "diff region outside" 2 "is not inside the 24x18 image" "$ICGRID" diff --region 20 20 30 30 "${f[0]}" "${f[1]}"
check "diff of one image" 2 "give two images" "$ICGRID" diff "${f[0]}"
[[ $fail -eq 0 ]]
