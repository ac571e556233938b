#!/usr/bin/env bash
# End-to-end test of the pipeline (scripts/grid/pipeline, scripts/compare.sh;
# docs/PIPELINE.md) on a six-frame walk into the Cornell box at 32x24 pixels:
#
#  1. scripts/compare.sh runs both modes (2 keyframes, 2 job slots, -ab 1);
#     every output the pipeline promises exists and checks out;
#  2. the two-pass frames are as bright as the single-pass ones (within 10% on
#     average over the frames, 25% for any one frame: both are the same
#     irradiance, cached differently), and pass 2 hits the cache more often;
#  3. idempotence: the same run again runs no job and touches no output;
#     after deleting one frame and one shard, the shard and the frame come back,
#     the merge is redone exactly when the shard came back with other bytes
#     (merged.icc records its shards' checksums), and the other frames are
#     rendered again exactly when
#     the new merged cache differs from the old one (frames must all come from
#     one merged cache); a shard replaced by another valid one makes a new
#     merged cache and every frame again;
#  4. a failing job stops the pipeline with a message naming the job and its
#     log; a folder of another configuration is refused.
#
# Needs ICGRID (the icgrid executable); run from anywhere.
set -euo pipefail

: "${ICGRID:?set ICGRID to the icgrid executable}"
export ICGRID
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-pipeline.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

fail() {
    echo "FAIL: $*" >&2
    exit 1
}

# mtime (nanoseconds) of a file
mtime() {
    stat -c %.9Y "$1"
}

# every output file with its mtime, for "nothing was touched"
snapshot() {
    find "$1" \( -path "$1/logs" -o -name report.md -o -name summary.txt -o -name config -o -name .lock \) -prune \
        -o -type f -printf '%P %T@\n' | sort
}

scene=scenes/cornell/cornell.rad
cat >"$tmp/keys.vf" <<'EOF'
-vtv -vp 278 273 -800 -vd 0 0 1 -vu 0 1 0 -vh 39.3 -vv 39.3
-vtv -vp 300 260 -450 -vd -0.05 0 1 -vu 0 1 0 -vh 45 -vv 45
-vtv -vp 330 250 -100 -vd -0.25 -0.05 1 -vu 0 1 0 -vh 55 -vv 55
EOF
"$ICGRID" path --frames 6 "$tmp/keys.vf" >"$tmp/walk.vf"
nframes=6
opts=(--keyframes 2 --jobs 2 -x 32 -y 24 -ab 1)

# ---- 1. both modes and the comparison ------------------------------------------
cmp_dir=$tmp/cmp
scripts/compare.sh --out "$cmp_dir" "${opts[@]}" "$tmp/walk.vf" "$scene" >"$tmp/compare.log" 2>&1 ||
    {
        cat "$tmp/compare.log" >&2
        fail "scripts/compare.sh failed"
    }
two=$cmp_dir/twopass
one=$cmp_dir/singlepass

for f in "$cmp_dir/report.md" "$cmp_dir/bfm.png" "$cmp_dir/bfm.csv" \
    "$two/keyframes.txt" "$two/merged.icc" "$two/bfm.csv" "$two/bfm.png" "$two/bfm_tiles.png" \
    "$two/bfm.txt" "$two/report.md" "$two/config" "$two/stats/merge.json" \
    "$one/bfm.csv" "$one/bfm.png" "$one/bfm.txt" "$one/report.md" "$one/config"; do
    [[ -s $f ]] || fail "missing or empty: $f"
done
if command -v ffmpeg >/dev/null; then
    [[ -s $two/walk.mp4 && -s $one/walk.mp4 ]] || fail "no walk.mp4"
fi
[[ ! -e $one/pass1 && ! -e $one/merged.icc ]] || fail "the single pass made pass-1 outputs"

mapfile -t keys <"$two/keyframes.txt"
[[ ${#keys[@]} -eq 2 ]] || fail "keyframes.txt has ${#keys[@]} lines, expected 2"
for k in "${keys[@]}"; do
    [[ $k =~ ^[0-9]+$ ]] || fail "keyframes.txt: '$k' is not a frame number"
    ((k < nframes)) || fail "keyframes.txt: '$k' is not a frame of the path"
    shard=$two/pass1/shard_$(printf %04d "$k").icc
    "$ICGRID" cache verify "$shard" >/dev/null || fail "bad or missing shard $shard"
    [[ -s $two/stats/prepass_$(printf %04d "$k").json ]] || fail "no prepass statistics for keyframe $k"
done
"$ICGRID" cache verify "$two/merged.icc" >/dev/null || fail "merged.icc does not verify"

for dir in "$two" "$one"; do
    for ((k = 0; k < nframes; k++)); do
        kk=$(printf %04d "$k")
        for f in "frames/frame_$kk.exr" "png/frame_$kk.png" "stats/frame_$kk.json"; do
            [[ -s $dir/$f ]] || fail "missing $dir/$f"
        done
    done
    n=$(find "$dir/frames" -name 'frame_*.exr' | wc -l)
    [[ $n -eq $nframes ]] || fail "$dir/frames holds $n frames, expected $nframes"
    rows=$(($(wc -l <"$dir/bfm.csv") - 1))
    [[ $rows -eq $nframes ]] || fail "$dir/bfm.csv has $rows rows, expected $nframes"
    grep -q 'level-0 hit ratio mean' "$dir/report.md" || fail "$dir/report.md: no hit ratio"
    grep -qE '^\| BFM \| [0-9]' "$dir/report.md" || fail "$dir/report.md: no BFM"
done
grep -q 'Makespan: \*\*' "$two/report.md" || fail "twopass report.md: no makespan"
grep -qE '^\| shard_[0-9]{4}\.icc \| [0-9]+ \|' "$two/report.md" || fail "twopass report.md: no shard table"
grep -q '^Merge: records: in ' "$two/report.md" || fail "twopass report.md: no merge records"
rows=$(($(wc -l <"$cmp_dir/bfm.csv") - 1))
[[ $rows -eq $((2 * nframes)) ]] || fail "compare bfm.csv has $rows rows, expected $((2 * nframes))"
grep -qE '^\| makespan \(s\) \| [0-9.]+ \| [0-9.]+ \| \*\*[0-9.]+\*\* \|' "$cmp_dir/report.md" ||
    fail "compare report.md: no makespan and speed-up"
grep -q '^| BFM mean |' "$cmp_dir/report.md" || fail "compare report.md: no BFM"
grep -q '^| mean level-0 hit ratio |' "$cmp_dir/report.md" || fail "compare report.md: no hit ratio"

# ---- 2. the two passes give the single pass's brightness -------------------
for ((k = 0; k < nframes; k++)); do
    kk=$(printf %04d "$k")
    "$ICGRID" diff "$two/frames/frame_$kk.exr" "$one/frames/frame_$kk.exr" | awk '$1 == "mean" { print $2, $3 }'
done | awk '{ d = ($1 - $2) / $2; if (d < 0) d = -d; s += d; n++; if (d > worst) worst = d }
            END { printf "brightness: two-pass against single-pass frames: mean |difference| %.1f%%, worst %.1f%%\n",
                         100 * s / n, 100 * worst
                  exit !(n == 6 && s / n <= 0.10 && worst <= 0.25) }' ||
    fail "two-pass frames are not as bright as single-pass ones"
# ... and pass 2 interpolates from the merged cache where the single pass must compute.
h_two=$(sed -n 's/^hit_ratio_mean=//p' "$two/summary.txt")
h_one=$(sed -n 's/^hit_ratio_mean=//p' "$one/summary.txt")
echo "mean level-0 hit ratio: two-pass $h_two, single-pass $h_one"
awk -v a="$h_two" -v b="$h_one" 'BEGIN { exit !(a > b + 0.1) }' ||
    fail "pass 2 hardly uses the merged cache (hit ratio $h_two against $h_one)"

# ---- 3. idempotence -----------------------------------------------------------
before=$(snapshot "$two")
scripts/grid/pipeline --config "$two/config" >"$tmp/rerun.log" 2>&1 || {
    cat "$tmp/rerun.log" >&2
    fail "rerun failed"
}
grep -q '(0 of 9 jobs run)' "$tmp/rerun.log" || {
    cat "$tmp/rerun.log" >&2
    fail "the rerun ran jobs"
}
[[ $(snapshot "$two") == "$before" ]] || fail "the rerun touched outputs: $(diff <(echo "$before") <(snapshot "$two") || true)"

# One frame and one shard deleted.
k_gone=${keys[1]}
shard_gone=$two/pass1/shard_$(printf %04d "$k_gone").icc
shard_kept=$two/pass1/shard_$(printf %04d "${keys[0]}").icc
frame_gone=$two/frames/frame_0003.exr
cp -p "$two/merged.icc" "$tmp/merged.old.icc"
cp -p "$shard_gone" "$tmp/shard.old.icc"
t_kept=$(mtime "$shard_kept")
t_merged=$(mtime "$two/merged.icc")
declare -A t_frame=()
for ((k = 0; k < nframes; k++)); do
    t_frame[$k]=$(mtime "$two/frames/frame_$(printf %04d "$k").exr")
done
rm "$shard_gone" "$frame_gone"
scripts/grid/pipeline --config "$two/config" >"$tmp/resume.log" 2>&1 || {
    cat "$tmp/resume.log" >&2
    fail "the run after deleting a frame and a shard failed"
}
"$ICGRID" cache verify "$shard_gone" >/dev/null || fail "the deleted shard did not come back"
"$ICGRID" diff "$frame_gone" "$frame_gone" >/dev/null || fail "the deleted frame did not come back"
[[ $(mtime "$shard_kept") == "$t_kept" ]] || fail "the shard that was there was made again"
grep -q '^pass 1: 1 job to run (1 already done)' "$tmp/resume.log" || fail "pass 1 did not run just one job"
# merged.icc records the checksums of its shards: a shard made again with the
# same bytes leaves it valid, one with other bytes is merged again
if cmp -s "$tmp/shard.old.icc" "$shard_gone"; then
    [[ $(mtime "$two/merged.icc") == "$t_merged" ]] || fail "the merge was redone though the shard came back the same"
else
    [[ $(mtime "$two/merged.icc") != "$t_merged" ]] || fail "the merge was not redone after a shard changed"
fi
if cmp -s "$tmp/merged.old.icc" "$two/merged.icc"; then
    # The same merged cache again: only the deleted frame is rendered.
    echo "resume: the merged cache came out the same; only the deleted frame rendered again"
    grep -q '^pass 2: 1 job to run (5 already done)' "$tmp/resume.log" || fail "pass 2 did not run just one job"
    for ((k = 0; k < nframes; k++)); do
        ((k == 3)) && continue
        [[ $(mtime "$two/frames/frame_$(printf %04d "$k").exr") == "${t_frame[$k]}" ]] ||
            fail "frame $k was rendered again from an unchanged merged cache"
    done
else
    # Another merged cache: every frame again, so that all come from one cache.
    echo "resume: the merged cache changed; every frame rendered again"
    grep -q "^pass 2: $nframes jobs to run (0 already done)" "$tmp/resume.log" || fail "pass 2 did not rerun every frame"
    for ((k = 0; k < nframes; k++)); do
        [[ $(mtime "$two/frames/frame_$(printf %04d "$k").exr") != "${t_frame[$k]}" ]] ||
            fail "frame $k was not rendered again from the new merged cache"
    done
fi

# A shard replaced by another valid one (newer, other records): the merge is
# redone, gives another cache, and every frame is rendered again from it.
for ((k = 0; k < nframes; k++)); do
    t_frame[$k]=$(mtime "$two/frames/frame_$(printf %04d "$k").exr")
done
cp "$shard_kept" "$shard_gone.tmp.x"
mv "$shard_gone.tmp.x" "$shard_gone"
cp -p "$two/merged.icc" "$tmp/merged.old.icc"
scripts/grid/pipeline --config "$two/config" >"$tmp/replaced.log" 2>&1 || {
    cat "$tmp/replaced.log" >&2
    fail "the run after replacing a shard failed"
}
grep -q '^pass 1: 0 jobs to run (2 already done)' "$tmp/replaced.log" || fail "a valid replaced shard was made again"
grep -q '^merge: 1 job to run' "$tmp/replaced.log" || fail "no merge after a shard was replaced"
! cmp -s "$tmp/merged.old.icc" "$two/merged.icc" || fail "the merge of other shards gave the same cache"
grep -q "^pass 2: $nframes jobs to run (0 already done)" "$tmp/replaced.log" ||
    fail "the frames were not all rendered again from the new merged cache"
for ((k = 0; k < nframes; k++)); do
    [[ $(mtime "$two/frames/frame_$(printf %04d "$k").exr") != "${t_frame[$k]}" ]] ||
        fail "frame $k was not rendered again from the new merged cache"
done

# ---- a BFM region: only the evaluation is redone, over the region ----------
scripts/grid/pipeline --config "$two/config" --bfm-region 0 0 16 12 >"$tmp/region.log" 2>&1 || {
    cat "$tmp/region.log" >&2
    fail "a rerun with --bfm-region failed"
}
grep -q '(0 of [0-9]* jobs run)' "$tmp/region.log" || fail "--bfm-region made jobs run again"
grep -q 'region 0 0 16 12' "$two/bfm.txt" || fail "--bfm-region did not reach icgrid bfm"

# ---- 4. errors --------------------------------------------------------------
status=0
scripts/grid/pipeline --mode singlepass --out "$tmp/bad" -x 32 -y 24 --jobs 2 --spp 0 "$tmp/walk.vf" "$scene" \
    >"$tmp/bad.log" 2>&1 || status=$?
[[ $status -eq 1 ]] || fail "a failing job gave exit status $status, expected 1"
grep -qE "job frame_[0-9]{4} failed \(exit status [0-9]+\); its log: $tmp/bad/logs/frame_[0-9]{4}.log" "$tmp/bad.log" ||
    {
        cat "$tmp/bad.log" >&2
        fail "no message naming the failed job and its log"
    }
status=0
scripts/grid/pipeline --config "$two/config" -ab 2 >"$tmp/other.log" 2>&1 || status=$?
[[ $status -eq 2 ]] || fail "a folder of another configuration gave exit status $status, expected 2"
grep -q 'holds a run with another configuration' "$tmp/other.log" || fail "a folder of another configuration was not refused"

echo "pipeline: ok"
