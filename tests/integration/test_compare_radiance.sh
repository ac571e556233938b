#!/usr/bin/env bash
# The four-way comparison (scripts/compare.sh --radiance; docs/PIPELINE.md,
# "Comparing with Radiance") and scripts/radiance/walk.sh, on the first four
# frames of scenes/doorway/walk.vf at 32x24 with Radiance 6.0 (pyradiance):
#
#  1. walk.sh alone: both modes give every frame as a Radiance picture of
#     icgrid's size; shared mode writes its ambient file, independent mode none;
#     summary.txt has the figures; a rerun renders nothing, a deleted frame
#     comes back alone;
#  2. compare.sh --radiance: four frame folders of four frames, one BFM table
#     of four series, the references (first, middle and last frame, and rpict's
#     of the first), a report whose table has the four columns and a number in
#     every cell of the makespan, BFM, flicker and RMSE rows;
#  3. running it again renders nothing (no frame or reference is touched);
#  4. bad options: exit status 2, a message, and nothing run or written.
#
# Needs ICGRID (the icgrid executable); run from anywhere.
set -euo pipefail

: "${ICGRID:?set ICGRID to the icgrid executable}"
export ICGRID
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
# shellcheck source=tests/radiance/env.sh
. tests/radiance/env.sh
radiance_env

tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-compare-radiance.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail=0
# shellcheck source=tests/integration/check.sh
. tests/integration/check.sh

bad() {
    echo "FAIL $*"
    fail=$((fail + 1))
}

# every file under the folders with its mtime, for "nothing was rendered again"
snapshot() {
    find "$@" -type f \( -name '*.exr' -o -name '*.hdr' -o -name '*.icc' -o -name ambient.amb \) -printf '%p %T@\n' | sort
}

scene=scenes/doorway/doorway.rad
head -n 4 scenes/doorway/walk.vf >"$tmp/walk.vf"
ambient=(-ab 1 -ad 64 -as 16 -aa 0.3)

# ---- 1. walk.sh alone -----------------------------------------------------------
for mode in shared independent; do
    check "walk.sh --mode $mode" 0 "" scripts/radiance/walk.sh --mode "$mode" --out "$tmp/$mode" --jobs 2 -q \
        -x 32 -y 24 "${ambient[@]}" "$tmp/walk.vf" "$scene"
    n=$(find "$tmp/$mode/frames" -name 'frame_*.hdr' | wc -l)
    [[ $n -eq 4 ]] || bad "walk.sh --mode $mode: $n frames, expected 4"
    for k in 0 1 2 3; do
        f=$tmp/$mode/frames/frame_000$k.hdr
        [[ $(head -c 10 "$f" 2>/dev/null) == "#?RADIANCE" ]] || bad "walk.sh --mode $mode: $f is no Radiance picture"
    done
    for key in "mode=$mode" frames=4 frames_rendered=4; do
        grep -qx "$key" "$tmp/$mode/summary.txt" || bad "walk.sh --mode $mode: summary.txt lacks $key"
    done
    grep -qE '^makespan=[0-9.]+$' "$tmp/$mode/summary.txt" || bad "walk.sh --mode $mode: no makespan"
    grep -qE '^job_seconds=[0-9.]+$' "$tmp/$mode/summary.txt" || bad "walk.sh --mode $mode: no job_seconds"
done
[[ -s $tmp/shared/ambient.amb ]] || bad "walk.sh --mode shared wrote no ambient.amb"
[[ ! -e $tmp/independent/ambient.amb ]] || bad "walk.sh --mode independent wrote an ambient file"
grep -q -- '-lw 0' "$tmp/shared/summary.txt" || bad "walk.sh: rpict did not get -lw 0"
# the size rule of icgrid and rpict (-x -y maxima, square pixels) gives one size
"$ICGRID" render -vf "$tmp/walk.vf" --frame 0 -x 32 -y 24 -ab 1 -q -o "$tmp/icgrid_0000.exr" "$scene"
check "rpict's and icgrid's frame of one size" 0 "pixels" "$ICGRID" diff "$tmp/shared/frames/frame_0000.hdr" \
    "$tmp/icgrid_0000.exr"

before=$(snapshot "$tmp/shared")
check "walk.sh rerun" 0 "0 of 4 frames to render (4 already done)" scripts/radiance/walk.sh --mode shared \
    --out "$tmp/shared" -x 32 -y 24 "${ambient[@]}" "$tmp/walk.vf" "$scene"
[[ $(snapshot "$tmp/shared") == "$before" ]] || bad "walk.sh rerun touched frames"
rm "$tmp/independent/frames/frame_0002.hdr"
check "walk.sh after a deleted frame" 0 "1 of 4 frames to render (3 already done)" scripts/radiance/walk.sh \
    --mode independent --out "$tmp/independent" -x 32 -y 24 "${ambient[@]}" "$tmp/walk.vf" "$scene"
[[ -s $tmp/independent/frames/frame_0002.hdr ]] || bad "walk.sh did not render the deleted frame again"
check "walk.sh on a folder of other settings" 2 "holds frames of other settings" scripts/radiance/walk.sh \
    --mode independent --out "$tmp/independent" -x 32 -y 24 -ab 2 "$tmp/walk.vf" "$scene"

# ---- 2. the four-way comparison -----------------------------------------------
out=$tmp/cmp
# -lr means the same to rpict (it goes to Radiance and the references),
# --seed is icgrid's own (it does not)
args=(--radiance --out "$out" --keyframes 2 --jobs 2 -x 32 -y 24 "${ambient[@]}" -lr 6 --seed 1
    --reference-opts "-aa 0.2 -ad 128 -as 32 --spp 4" "$tmp/walk.vf" "$scene")
check "compare.sh --radiance" 0 "report: $out/report.md" scripts/compare.sh "${args[@]}"
cp "$tmp/out" "$tmp/first.log"
for s in singlepass twopass radiance_independent radiance_shared; do
    n=$(find "$out/$s/frames" -name 'frame_*.exr' -o -name 'frame_*.hdr' | wc -l)
    [[ $n -eq 4 ]] || bad "$s/frames holds $n frames, expected 4"
done
rows=$(($(wc -l <"$out/bfm.csv") - 1))
[[ $rows -eq 16 ]] || bad "bfm.csv has $rows rows, expected 16 (4 series of 4 frames)"
[[ -s $out/bfm.png ]] || bad "no bfm.png"
for f in frame_0000.exr frame_0001.exr frame_0003.exr radiance_frame_0000.hdr; do
    [[ -s $out/reference/$f ]] || bad "no reference/$f (default frames: first, middle, last)"
done
report=$out/report.md
grep -qE '^\| +\| icgrid single pass \| icgrid two passes \| Radiance independent \| Radiance shared \|$' "$report" ||
    bad "report.md: no table of the four columns"
num='[0-9][0-9.eE+-]*'
for label in 'makespan to the frames \(s\)' 'speed-up over Radiance shared' 'makespan with the evaluation \(s\)' \
    'sum of job times \(s\)' 'BFM mean' 'BFM p95' 'flicker index mean' 'flicker index p95' \
    'relative RMSE, frame 0' 'relative RMSE, frame 1' 'relative RMSE, frame 3'; do
    grep -qE "^\| $label \|( $num \|){4}$" "$report" || bad "report.md: the row '$label' lacks four numbers"
done
grep -qE "^\| relative RMSE, mean of 3 \|( \*\*$num\*\* \|){4}$" "$report" || bad "report.md: no mean RMSE row"
grep -qE "relative RMSE \*\*$num\*\*, mean luminance" "$report" || bad "report.md: no check against rpict's reference"
for col in "icgrid single pass" "icgrid two passes" "Radiance independent" "Radiance shared"; do
    grep -q "^\*\*$col\*\*" "$report" || bad "report.md: no paragraph on the column '$col'"
done
grep -q -- '-af .*ambient.amb' "$report" || bad "report.md: the shared mode's rpict command lacks -af"
grep -qE -- '^    rpict VIEW_LINE_K .*-lr 6 .*-af ' "$report" || bad "report.md: -lr 6 did not reach rpict"
grep -qE -- '^    rpict -vtv .*-lr 6 .*scene.oct' "$report" || bad "report.md: -lr 6 did not reach rpict's reference"
grep -qE -- "^    [^ ]*icgrid render .*-lr 6 .*frame_0000.exr" "$report" || bad "report.md: -lr 6 did not reach the reference"
! grep -qE -- '^    rpict .*--seed' "$report" || bad "report.md: icgrid's --seed reached rpict"

# ---- 3. again: nothing is rendered ----------------------------------------------
before=$(snapshot "$out")
check "compare.sh --radiance again" 0 "reference: 0 rendered, 4 already done" scripts/compare.sh "${args[@]}"
grep -q '0 of 4 frames to render' "$tmp/out" || bad "the rerun rendered Radiance frames"
[[ $(snapshot "$out") == "$before" ]] ||
    bad "the rerun touched frames: $(diff <(echo "$before") <(snapshot "$out") || true)"

# ---- 4. bad options --------------------------------------------------------------
check "reference frame off the path" 2 "frame 9 is not on the path" scripts/compare.sh --radiance \
    --out "$tmp/bad1" --reference-frames "0 9" -x 32 -y 24 "$tmp/walk.vf" "$scene"
check "reference option icgrid lacks" 2 "-zz is not an option of icgrid render" scripts/compare.sh --radiance \
    --out "$tmp/bad2" --reference-opts "-zz 1" -x 32 -y 24 "$tmp/walk.vf" "$scene"
check "Radiance option without --radiance" 2 "give --radiance too" scripts/compare.sh --out "$tmp/bad3" \
    --no-reference -x 32 -y 24 "$tmp/walk.vf" "$scene"
check "rpict option rpict refuses" 2 "rpict refuses" scripts/compare.sh --radiance --out "$tmp/bad4" \
    --rpict-opts "-zz" -x 32 -y 24 "$tmp/walk.vf" "$scene"
check "walk.sh without a mode" 2 "--mode must be shared or independent" scripts/radiance/walk.sh \
    --out "$tmp/bad5" "$tmp/walk.vf" "$scene"
check "a Radiance scene that is no file" 2 "--radiance-scene: $tmp/none.rad is not a file" scripts/compare.sh \
    --radiance --out "$tmp/bad6" --radiance-scene "$tmp/none.rad" -x 32 -y 24 "$tmp/walk.vf" "$scene"
for d in bad1 bad2 bad3 bad4 bad5 bad6; do
    [[ ! -e $tmp/$d ]] || bad "a refused run wrote $tmp/$d"
done

if ((fail)); then
    echo "compare --radiance: $fail failed"
    exit 1
fi
echo "compare --radiance: ok"
