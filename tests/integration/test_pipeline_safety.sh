#!/usr/bin/env bash
# timeout: 600
# The pipeline (scripts/grid/pipeline) with what a shared file system and
# many hands bring (issue 14):
#  1. --out on a folder of the user's: its files named like temporaries
#     (notes.tmp.txt, sub/a.tmp.1, frames/x.tmp.123.4) survive every run,
#     while a killed job's temporary in a folder the pipeline made goes;
#  2. merged.icc replaced by another valid cache is merged again;
#  3. a valid shard of another scene is made again, and the run succeeds;
#  4. a disk too full for the copy of icgrid: a clear message, exit 2, and no
#     bin/icgrid.tmp.* left behind.
# Needs ICGRID (the icgrid executable); run from anywhere.
set -euo pipefail

: "${ICGRID:?set ICGRID to the icgrid executable}"
export ICGRID
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-pipeline-safety.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() {
    echo "FAIL: $*" >&2
    exit 1
}
run() { # LOG ARGS...: the pipeline, which must succeed
    local log=$1
    shift
    scripts/grid/pipeline "$@" >"$log" 2>&1 || {
        cat "$log" >&2
        fail "pipeline $* failed"
    }
}

scene=scenes/cornell/cornell.rad
cat >"$tmp/keys.vf" <<'VF'
-vtv -vp 278 273 -800 -vd 0 0 1 -vu 0 1 0 -vh 39.3 -vv 39.3
-vtv -vp 300 260 -450 -vd -0.05 0 1 -vu 0 1 0 -vh 45 -vv 45
VF
"$ICGRID" path --frames 4 "$tmp/keys.vf" >"$tmp/walk.vf"
opts=(--keyframes 2 --jobs 2 -x 16 -y 12 -ab 1 --spp 1)

# ---- 1. the user's files in --out --------------------------------------------
out=$tmp/mine
mkdir -p "$out/sub" "$out/frames"
for f in notes.tmp.txt sub/a.tmp.1 frames/x.tmp.123.4; do
    echo "the user's" >"$out/$f"
done
run "$tmp/first.log" --out "$out" "${opts[@]}" "$tmp/walk.vf" "$scene"
# a job killed while writing leaves its temporary in a folder the pipeline made
: >"$out/pass1/shard_0000.icc.tmp.99999.1"
run "$tmp/second.log" --config "$out/config"
for f in notes.tmp.txt sub/a.tmp.1 frames/x.tmp.123.4; do
    [[ -f $out/$f && $(<"$out/$f") == "the user's" ]] || fail "the pipeline removed or changed the user's $f"
done
[[ ! -e $out/pass1/shard_0000.icc.tmp.99999.1 ]] || fail "a killed job's temporary was left in pass1/"
grep -q '^pass 2: 0 jobs to run' "$tmp/second.log" || fail "the second run rendered frames again"

# ---- 2. merged.icc replaced by another valid cache ---------------------------
shard=$(ls "$out"/pass1/shard_*.icc | head -1)
cp "$shard" "$out/merged.icc.tmp.x"
mv "$out/merged.icc.tmp.x" "$out/merged.icc"
touch "$out/merged.icc" # newer than the shards, as a merge's would be: only its content tells
run "$tmp/replaced.log" --config "$out/config"
grep -q '^merge: 1 job to run' "$tmp/replaced.log" || fail "a replaced merged.icc was used without merging again"
cmp -s "$shard" "$out/merged.icc" && fail "merged.icc is still the replacement"

# ---- 3. a shard of another scene ---------------------------------------------
other=$tmp/other.rad
cat >"$other" <<'RAD'
void plastic grey 0 0 5 .5 .5 .5 0 0
void light lamp 0 0 3 10 10 10
lamp sphere bulb 0 0 4 0 0 5 1
grey polygon floor 0 0 12 -50 -50 0  50 -50 0  50 50 0  -50 50 0
RAD
"$ICGRID" prepass -vp 0 -10 3 -vd 0 1 0 -x 16 -y 12 -ab 1 -q --cache-out "$tmp/foreign.icc" "$other"
cp "$tmp/foreign.icc" "$shard"
run "$tmp/foreign.log" --config "$out/config"
grep -q "$(basename "$shard") was made for another scene" "$tmp/foreign.log" ||
    fail "a shard of another scene was not noticed"
grep -q '^pass 1: 1 job to run' "$tmp/foreign.log" || fail "the shard of another scene was not made again"
[[ $("$ICGRID" cache info "$shard" | sed -n 's/^scene hash: *//p') != \
    $("$ICGRID" cache info "$tmp/foreign.icc" | sed -n 's/^scene hash: *//p') ]] || fail "the foreign shard stayed"

# ---- 4. a disk too full for the copy of icgrid --------------------------------
full=$tmp/full
status=0
(
    trap '' XFSZ      # a write past the limit fails (EFBIG) instead of killing the writer,
    ulimit -f 256     # as on a full disk: icgrid itself is bigger than 128 KiB
    scripts/grid/pipeline --out "$full" "${opts[@]}" "$tmp/walk.vf" "$scene"
) >"$tmp/full.log" 2>&1 || status=$?
((status == 2)) || {
    cat "$tmp/full.log" >&2
    fail "a full disk: exit status $status, not 2"
}
grep -q "cannot copy .* into $full/bin" "$tmp/full.log" || {
    cat "$tmp/full.log" >&2
    fail "a full disk: no clear message"
}
! ls "$full"/bin/icgrid.tmp.* >/dev/null 2>&1 || fail "a full disk left bin/icgrid.tmp.* behind"
echo "test_pipeline_safety: ok"
