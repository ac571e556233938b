#!/usr/bin/env bash
# tests/stress/kill_pass2.sh [FRAMES] [KILLS]: a two-pass walk of FRAMES
# frames (default 1000) of the Cornell box at 16 x 12 through the local
# backend, while pass-2 jobs are killed (SIGKILL) at random moments, KILLS
# of them (default 25); the pipeline stops at a failed job, and is run again
# (--config) until it finishes. Then every frame must be there and check out
# (icgrid diff F F, its preview and statistics beside it). Prints the
# figures: frames, kills, runs, seconds. `make stress` runs it; too long for
# `make test`.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
frames=${1:-1000} kills_wanted=${2:-25}
ICGRID=${ICGRID:-$PWD/bin/icgrid}
export ICGRID
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-killpass2.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/keys.vf" <<'VF'
-vtv -vp 278 273 -800 -vd 0 0 1 -vu 0 1 0 -vh 39.3 -vv 39.3
-vtv -vp 300 260 -450 -vd -0.05 0 1 -vu 0 1 0 -vh 45 -vv 45
-vtv -vp 330 250 -100 -vd -0.25 -0.05 1 -vu 0 1 0 -vh 55 -vv 55
VF
"$ICGRID" path --frames "$frames" "$tmp/keys.vf" >"$tmp/walk.vf"
out=$tmp/run
args=(--out "$out" --keyframes 4 --jobs 2 -x 16 -y 12 -ab 1 --spp 1 "$tmp/walk.vf" scenes/cornell/cornell.rad)

killer() { # kills pass-2 jobs of this run (render, not prepass) until $kills_wanted are done
    local n=0
    while ((n < kills_wanted)); do
        sleep "0.$((RANDOM % 900 + 100))"
        local pid
        pid=$(pgrep -f "^$out/bin/icgrid render .*--cache-in" | shuf -n 1 || true)
        [[ -n $pid ]] || continue
        kill -KILL "$pid" 2>/dev/null && n=$((n + 1)) && echo "$n" >"$tmp/kills"
    done
}
echo 0 >"$tmp/kills"
t0=$(date +%s)
killer &
killer_pid=$!
runs=0
while :; do
    runs=$((runs + 1))
    if ((runs == 1)); then
        status=0
        scripts/grid/pipeline "${args[@]}" >"$tmp/run$runs.log" 2>&1 || status=$?
    else
        status=0
        scripts/grid/pipeline --config "$out/config" >"$tmp/run$runs.log" 2>&1 || status=$?
    fi
    ((status == 0)) && break
    grep -q 'failed' "$tmp/run$runs.log" || { cat "$tmp/run$runs.log" >&2; echo "kill_pass2: a run failed for another reason" >&2; exit 1; }
    ((runs < 200)) || { echo "kill_pass2: not finished after 200 runs" >&2; exit 1; }
done
kill "$killer_pid" 2>/dev/null || true
wait "$killer_pid" 2>/dev/null || true
t1=$(date +%s)
bad=0
for ((k = 0; k < frames; k++)); do
    kk=$(printf %04d "$k")
    f=$out/frames/frame_$kk.exr
    if ! "$ICGRID" diff "$f" "$f" >/dev/null 2>&1 || [[ ! -s $out/png/frame_$kk.png || ! -s $out/stats/frame_$kk.json ]]; then
        bad=$((bad + 1))
        echo "kill_pass2: frame $k missing or bad" >&2
    fi
done
left=$(find "$out" -name '*.tmp.*' | wc -l)
echo "kill_pass2: $frames frames, $(<"$tmp/kills") pass-2 jobs killed, $runs runs of the pipeline, $((t1 - t0)) s; frames missing or bad: $bad; temporaries left: $left"
((bad == 0))
