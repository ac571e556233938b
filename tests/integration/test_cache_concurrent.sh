#!/usr/bin/env bash
# Renders sharing one -af file at the same time lose no records (issue 14,
# defect 3). Each writer locks the file, re-reads it as it is now and appends
# only the records it made itself, so the final file holds the base and the
# new records of every render; before the fix the last writer won and the
# others' records vanished from a file that still verified.
set -euo pipefail
cd "$(dirname "$0")/../.."
: "${ICGRID:?set ICGRID to the icgrid executable}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0
problem() { echo "test_cache_concurrent: $*" >&2; failed=1; }

scene=scenes/cornell/cornell.rad
# -n 1 and about a second each: the three renders overlap, so each reads the
# file before another writes it back (the case that used to lose records)
opts=(-vf scenes/cornell/default.vf -ab 1 -aa 0.15 -ad 256 -as 64 -n 1 -q)
stat_of() { grep -o "\"$2\": [0-9]*" "$1" | head -1 | awk '{print $2}'; }
count_of() { "$ICGRID" cache info "$1" | awk '/^records:/ {print $2}'; }

af=$tmp/shared.icc
"$ICGRID" render "${opts[@]}" -x 16 -y 16 -o "$tmp/base.exr" -af "$af" "$scene"
base=$(count_of "$af")

views=("-vp 278 273 -800 --seed 1" "-vp 150 300 -500 --seed 2" "-vp 420 200 -650 --seed 3")
pids=()
for i in 0 1 2; do
    # shellcheck disable=SC2086 # the view is words
    "$ICGRID" render "${opts[@]}" -x 96 -y 96 ${views[$i]} -o "$tmp/v$i.exr" -af "$af" \
        --stats "$tmp/v$i.json" "$scene" 2>"$tmp/err$i" &
    pids+=($!)
done
for i in 0 1 2; do
    wait "${pids[$i]}" || problem "render $i failed: $(cat "$tmp/err$i")"
done

# what each render made: the records it held at the end less the base it read
# (stated so that it holds whether or not -af's records count as the base)
want=$base
made=()
for i in 0 1 2; do
    n=$(($(stat_of "$tmp/v$i.json" records_base) + $(stat_of "$tmp/v$i.json" records_created) - base))
    made+=("$n")
    want=$((want + n))
done
"$ICGRID" cache verify "$af" >/dev/null || problem "the shared file does not verify"
got=$(count_of "$af")
echo "test_cache_concurrent: base $base, new ${made[*]}, expected $want, file holds $got"
[ "$got" -eq "$want" ] || problem "the shared file holds $got records, base + new of each render is $want"

# the lock file stays beside it (removing it would break the lock), nothing else
left=$(cd "$tmp" && find . -name 'shared.icc*' ! -name shared.icc ! -name shared.icc.lock | wc -l)
[ "$left" -eq 0 ] || problem "files left beside the cache: $(ls "$tmp")"

# a later render still refuses the file for another scene, without touching it
sum=$(cksum < "$af")
status=0
"$ICGRID" render "${opts[@]}" -x 8 -y 8 -o "$tmp/x.exr" -af "$af" scenes/checks/quadrics.rad 2>"$tmp/err" || status=$?
[ "$status" -eq 2 ] || problem "another scene's render exited $status, expected 2"
grep -q "another scene" "$tmp/err" || problem "no 'another scene' in: $(cat "$tmp/err")"
[ "$(cksum < "$af")" = "$sum" ] || problem "a refused render changed the shared file"
exit $failed
