#!/usr/bin/env bash
# timeout: 400
# Jobs killed (SIGKILL) at random moments never leave a file a later step
# would accept (issue 14): render, prepass and merge are each started and
# killed KILLS times (default 10) at a moment drawn uniformly over 1.2 times
# their run's length; after each kill every output at its final name must
# check out (frames: icgrid diff F F; caches: icgrid cache verify; PNG: its
# signature and size; statistics: JSON), whatever else is missing. Prints how
# many kills left all, some or none of the outputs.
# Needs ICGRID; run from anywhere.
set -euo pipefail
: "${ICGRID:?set ICGRID to the icgrid executable}"
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-kill.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
kills=${KILLS:-10}
fail=0
RANDOM=${KILL_SEED:-14}

valid() { # FILE: whether a later step would accept it, and it is sound
    case $1 in
        *.exr) "$ICGRID" diff "$1" "$1" >/dev/null 2>&1 ;;
        *.icc) "$ICGRID" cache verify "$1" >/dev/null 2>&1 ;;
        *.png) python3 -c 'import sys, zlib
d = open(sys.argv[1], "rb").read()
assert d[:8] == b"\x89PNG\r\n\x1a\n" and d.endswith(b"IEND\xaeB`\x82")' "$1" 2>/dev/null ;;
        *.json) python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$1" 2>/dev/null ;;
        *) return 1 ;;
    esac
}

# trial NAME OUTPUTS -- COMMAND...: runs COMMAND once to learn its length,
# then kills it KILLS times
trial() {
    local name=$1 outputs=() all=0 some=0 none=0
    shift
    while [[ $1 != -- ]]; do
        outputs+=("$1")
        shift
    done
    shift
    local t0 t1 ms
    t0=$(date +%s%N)
    "$@" >/dev/null 2>&1 || { echo "FAIL $name: the command fails on its own"; fail=$((fail + 1)); return; }
    t1=$(date +%s%N)
    ms=$(((t1 - t0) / 1000000))
    for ((i = 0; i < kills; i++)); do
        rm -f "${outputs[@]}"
        local at=$((RANDOM % (ms * 12 / 10 + 1)))
        "$@" >/dev/null 2>&1 &
        local pid=$!
        sleep "$(printf '%d.%03d' $((at / 1000)) $((at % 1000)))"
        kill -KILL "$pid" 2>/dev/null || true
        wait "$pid" 2>/dev/null || true
        local present=0 o
        for o in "${outputs[@]}"; do
            [[ -e $o ]] || continue
            present=$((present + 1))
            if ! valid "$o"; then
                echo "FAIL $name: killed at $at ms of $ms, $(basename "$o") was left and does not check out"
                fail=$((fail + 1))
            fi
        done
        if ((present == ${#outputs[@]})); then all=$((all + 1)); elif ((present)); then some=$((some + 1)); else none=$((none + 1)); fi
    done
    echo "$name: $kills kills over ${ms} ms runs: all outputs $all, some $some, none $none; every output left checks out"
}

scene=scenes/cornell/cornell.rad
view=(-vf scenes/cornell/default.vf -x 64 -y 48 -ab 1 -q)
d=$tmp/out
mkdir -p "$d"
trial render "$d/f.exr" "$d/f.png" "$d/f.json" "$d/f.icc" -- \
    "$ICGRID" render "${view[@]}" -o "$d/f.exr" --png "$d/f.png" --stats "$d/f.json" --cache-out "$d/f.icc" "$scene"
trial prepass "$d/s.icc" "$d/s.json" -- \
    "$ICGRID" prepass "${view[@]}" --cache-out "$d/s.icc" --stats "$d/s.json" "$scene"
# a merge of twenty shards: long enough to be caught in the middle
for k in $(seq 1 20); do
    "$ICGRID" prepass -vf scenes/cornell/default.vf -x 32 -y 24 -ab 1 -q --seed "$k" --cache-out "$tmp/shard$k.icc" "$scene"
done
trial merge "$d/m.icc" "$d/m.json" -- "$ICGRID" merge -o "$d/m.icc" --stats "$d/m.json" "$tmp"/shard*.icc
((fail == 0)) && echo "test_kill: ok"
((fail == 0))
