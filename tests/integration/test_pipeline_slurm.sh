#!/usr/bin/env bash
# The pipeline through Slurm (scripts/grid/pipeline --backend slurm) on a
# one-node cluster of this machine (scripts/grid/slurm-local.sh), against the
# local backend on the same configuration (scripts/grid/compare-backends.sh):
# a six-frame walk into the Cornell box at 32x24, two keyframes. Rendering
# with one thread a job is deterministic, so every frame and the merged
# cache must come out identical, and the comparison's report gives both
# makespans; --status reads the run, and the same submission again finds
# every job done and submits nothing.
set -euo pipefail
cd "$(dirname "$0")/../.."
NAME=slurm-test
# shellcheck source=tests/integration/slurm_walk.sh
. tests/integration/slurm_walk.sh
fail() {
    echo "FAIL: $*" >&2
    exit 1
}
opts=(--keyframes 2 --jobs 2 --threads 1 -x 32 -y 24 -ab 1)
scene=scenes/cornell/cornell.rad

# both backends on the same configuration, compared (scripts/grid/compare-backends.sh)
scripts/grid/compare-backends.sh --out "$tmp/cmp" "${opts[@]}" "$tmp/walk.vf" "$scene" >"$tmp/cmp.log" 2>&1 ||
    fail "the comparison failed: $(tail -n 5 "$tmp/cmp.log")"
grep -q "submitted as Slurm job array" "$tmp/cmp.log" || fail "no job array submitted: $(cat "$tmp/cmp.log")"
grep -q "Frames identical: \*\*6 of 6\*\*" "$tmp/cmp/report.md" || fail "frames differ: $(cat "$tmp/cmp/report.md")"
grep -q "merged cache: identical" "$tmp/cmp/report.md" || fail "the merged caches differ"
grep -q "^| makespan (s) | [0-9.]* | [0-9.]* |" "$tmp/cmp/report.md" || fail "the report lacks the two makespans"
grep -q "^Makespan: \*\*" "$tmp/cmp/slurm/report.md" || fail "the Slurm report gives no makespan"
[[ -s $tmp/cmp/slurm/walk.mp4 || ! -x $(command -v ffmpeg) ]] || fail "no video"
[[ $(cat "$tmp/cmp/slurm/slurm/status") == "done" ]] || fail "status is not done"

status=$(scripts/grid/pipeline --status "$tmp/cmp/slurm") || fail "--status failed"
grep -q "pass2 " <<<"$status" || fail "--status shows no pass 2: $status"

# the same submission again: everything is there, nothing goes to Slurm
scripts/grid/pipeline --config "$tmp/cmp/slurm/config" --wait >"$tmp/again.log" 2>&1 ||
    fail "the second submission failed: $(tail -n 3 "$tmp/again.log")"
grep -q "submitted as Slurm" "$tmp/again.log" && fail "the second submission submitted jobs: $(cat "$tmp/again.log")"

echo "pipeline-slurm: $(tail -n 1 "$tmp/cmp.log")"
