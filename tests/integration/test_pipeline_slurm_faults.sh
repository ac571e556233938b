#!/usr/bin/env bash
# The Slurm backend survives failures (scripts/grid/pipeline --backend slurm,
# on a one-node cluster of this machine): of three keyframes, one pass-1 task
# fails and one writes a damaged shard, and one pass-2 task is cancelled
# (scancel) while it renders. The merge uses the shard that is left and says
# which two it left out, the finishing job submits the missing frame again,
# and the run ends with every frame, no partial file under frames/, and the
# retry told in slurm/retries. Then a run whose pass-1 tasks all fail ends
# failed, the merge and the finishing job saying why.
set -euo pipefail
cd "$(dirname "$0")/../.."
NAME=slurm-faults
# shellcheck source=tests/integration/slurm_walk.sh
. tests/integration/slurm_walk.sh
real=$(realpath "$ICGRID")
fail() {
    echo "FAIL: $*" >&2
    [[ -d $tmp/run/logs/slurm ]] && tail -n 5 "$tmp"/run/logs/merge.log "$tmp"/run/logs/slurm/finish-*.log >&2
    exit 1
}

mapfile -t keys < <("$ICGRID" keyframes -n 3 "$tmp/walk.vf")
((${#keys[@]} == 3)) || fail "expected 3 keyframes, got ${keys[*]}"
bad=$(printf '%04d' "${keys[0]}") damaged=$(printf '%04d' "${keys[1]}")

# icgrid with the faults built in: the first keyframe's prepass fails, the
# second's writes a damaged shard, and the first render of frame 3 hangs
# until the test cancels its task
cat >"$tmp/icgrid" <<SH
#!/usr/bin/env bash
if [[ \$1 == prepass && " \$* " == *" --frame ${keys[0]} "* ]]; then
    echo "injected: this pass-1 task fails" >&2
    exit 3
fi
if [[ \$1 == prepass && " \$* " == *" --frame ${keys[1]} "* ]]; then
    "$real" "\$@" || exit
    shard=""
    prev=""
    for a in "\$@"; do [[ \$prev == --cache-out ]] && shard=\$a; prev=\$a; done
    printf 'not a cache' >"\$shard"
    exit 0
fi
if [[ \$1 == render && " \$* " == *" --frame 3 "* && ! -e $tmp/hung ]]; then
    touch "$tmp/hung"
    sleep 300
fi
exec "$real" "\$@"
SH
chmod +x "$tmp/icgrid"

ICGRID=$tmp/icgrid scripts/grid/pipeline --backend slurm --out "$tmp/run" --keyframes 3 --jobs 2 --threads 1 \
    -x 32 -y 24 -ab 1 "$tmp/walk.vf" scenes/cornell/cornell.rad >"$tmp/submit.log" 2>&1 ||
    fail "the submission failed: $(cat "$tmp/submit.log")"

# cancel frame 3's task while it renders (the pass-2 array covers frames 0..5)
pass2=$(awk '$1 == "pass2" { print $2; exit }' "$tmp/run/slurm/jobs")
for ((i = 0; i < 120; i++)); do
    [[ -e $tmp/hung ]] && break
    sleep 0.5
done
[[ -e $tmp/hung ]] || fail "frame 3's task never started"
scancel "${pass2}_3"

state=""
for ((i = 0; i < 200; i++)); do
    state=$(cat "$tmp/run/slurm/status" 2>/dev/null || true)
    [[ -n $state ]] && break
    sleep 0.5
done
[[ $state == "done" ]] || fail "the run ended '$state', not done"

for k in 0 1 2 3 4 5; do
    f=$tmp/run/frames/frame_$(printf '%04d' $k).exr
    "$ICGRID" diff "$f" "$f" >/dev/null 2>&1 || fail "frame $k is missing or damaged"
done
[[ -z $(find "$tmp/run/frames" -name '*.tmp*') ]] || fail "a partial frame was left under frames/"
merge_log=$(cat "$tmp/run/logs/merge.log")
grep -q "shard_$bad.icc is missing" <<<"$merge_log" || fail "the merge did not say shard_$bad is missing: $merge_log"
grep -q "shard_$damaged.icc does not verify" <<<"$merge_log" || fail "the merge did not leave out shard_$damaged: $merge_log"
grep -q "1 of 3 shards merged, 2 left out" <<<"$merge_log" || fail "the merge did not merge the one shard left: $merge_log"
grep -q "frame_0003" "$tmp/run/slurm/retries" || fail "no retry of frame 3 told: $(cat "$tmp/run/slurm/retries" 2>/dev/null)"
grep -q "shard_$bad.icc is missing" "$tmp/run/report.md" || fail "the report does not tell the missing shard"

# every pass-1 task fails: the merge fails, saying so, and the run ends
# failed with a message naming where to look, not with frames of no cache
cat >"$tmp/icgrid-none" <<SH
#!/usr/bin/env bash
[[ \$1 == prepass && " \$* " == *" --cache-out "* ]] && exit 3
exec "$real" "\$@"
SH
chmod +x "$tmp/icgrid-none"
if ICGRID=$tmp/icgrid-none scripts/grid/pipeline --backend slurm --wait --out "$tmp/none" --keyframes 2 --jobs 2 \
    --threads 1 -x 32 -y 24 -ab 1 "$tmp/walk.vf" scenes/cornell/cornell.rad >"$tmp/none.log" 2>&1; then
    fail "a run without any shard succeeded"
fi
[[ $(cat "$tmp/none/slurm/status") == failed ]] || fail "a run without any shard did not end failed"
grep -q "none of the 2 shards is there to merge" "$tmp/none/logs/merge.log" || fail "the merge did not say why"
grep -q "no valid merged.icc" "$tmp"/none/logs/slurm/finish-*.log || fail "the finishing job did not say why"
[[ -z $(find "$tmp/none/frames" -name '*.exr') ]] || fail "frames were rendered without a cache"
echo "pipeline-slurm-faults: a failed and a damaged shard left out, the cancelled frame rendered again; every frame" \
    "there; with no shard at all the run ends failed, saying why"
