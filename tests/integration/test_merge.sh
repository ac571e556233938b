#!/usr/bin/env bash
# `icgrid merge`: two shards of a small render (different seeds) merge into
# the same bytes in either order, the `records:` line adds up, the result is
# a valid cache that a render reads, and bad shards are refused with exit
# status 2, a message naming the file and the reason, and no output file,
# not even a temporary one (docs/CACHE.md, "Merging shards").
# Run from the repository root with ICGRID set.
set -euo pipefail
cd "$(dirname "$0")/../.."
: "${ICGRID:?set ICGRID to the icgrid executable}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-merge.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail=0
problem() {
    echo "FAIL $*"
    fail=$((fail + 1))
}

scene=scenes/checks/indirect.rad
opts=(-vf scenes/checks/indirect.vf -x 24 -y 24 -aa 0.2 -ab 1 -ad 64 -as 16 -q)
records_of() { echo $((($(stat -c %s "$1") - 104) / 84)); }

# ---- two shards ------------------------------------------------------------------
for seed in 1 2; do
    "$ICGRID" render "${opts[@]}" --seed "$seed" -o "$tmp/s$seed.exr" --cache-out "$tmp/s$seed.icc" "$scene"
done
n1=$(records_of "$tmp/s1.icc")
n2=$(records_of "$tmp/s2.icc")
[[ $n1 -gt 0 && $n2 -gt 0 ]] || { problem "the shards hold $n1 and $n2 records"; exit 1; }
cmp -s "$tmp/s1.icc" "$tmp/s2.icc" && problem "the two seeds gave the same shard"

# ---- merge in both orders --------------------------------------------------------
mkdir "$tmp/out"
"$ICGRID" merge -o "$tmp/out/ab.icc" --stats "$tmp/out/ab.json" "$tmp/s1.icc" "$tmp/s2.icc" >"$tmp/ab.txt"
"$ICGRID" merge -q -o "$tmp/out/ba.icc" "$tmp/s2.icc" "$tmp/s1.icc" >"$tmp/ba.txt"
cmp "$tmp/out/ab.icc" "$tmp/out/ba.icc" || problem "the merge depends on the order of the shards"
cmp -s "$tmp/ab.txt" "$tmp/ba.txt" || problem "the records: lines differ: $(<"$tmp/ab.txt") / $(<"$tmp/ba.txt")"
left=$(find "$tmp/out" -name '*.tmp.*' -printf '%f ')
[[ -z $left ]] || problem "temporary files left behind: $left"

out=$(records_of "$tmp/out/ab.icc")
line=$(<"$tmp/ab.txt")
if [[ $line =~ ^records:\ in\ ([0-9]+),\ pruned\ ([0-9]+),\ out\ ([0-9]+)$ ]]; then
    [[ ${BASH_REMATCH[1]} -eq $((n1 + n2)) ]] || problem "records in ${BASH_REMATCH[1]}, the shards hold $((n1 + n2))"
    [[ ${BASH_REMATCH[3]} -eq $out ]] || problem "records out ${BASH_REMATCH[3]}, the file holds $out"
    [[ $((BASH_REMATCH[2] + BASH_REMATCH[3])) -eq $((n1 + n2)) ]] || problem "pruned + out is not in: $line"
    [[ ${BASH_REMATCH[2]} -gt 0 ]] || problem "two renders of one view and nothing pruned: $line"
else
    problem "no records: line, stdout was: $line"
fi

# --stats
python3 - "$tmp/out/ab.json" "$((n1 + n2))" "$out" <<'EOF' || problem "--stats: $(cat "$tmp/out/ab.json")"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["command"] == "merge" and s["shards"] == 2, s
assert s["records_in"] == int(sys.argv[2]) and s["records_out"] == int(sys.argv[3]), s
assert s["pruned"] == s["records_in"] - s["records_out"], s
assert set(s["seconds"]) >= {"read", "prune", "write", "total"}, s
EOF

# ---- the merged cache is a cache -------------------------------------------------
"$ICGRID" cache verify "$tmp/out/ab.icc" >/dev/null || problem "cache verify refuses the merged file"
"$ICGRID" render "${opts[@]}" -o "$tmp/pass2.exr" --cache-in "$tmp/out/ab.icc" --stats "$tmp/pass2.json" "$scene" ||
    problem "a render with --cache-in merged.icc failed"
base=$(grep -o '"records_base": [0-9]*' "$tmp/pass2.json" | awk '{print $2}')
[[ $base == "$out" ]] || problem "the render loaded $base records of the merged $out"

# a shard given twice adds nothing, and is noted
"$ICGRID" merge -o "$tmp/out/aab.icc" "$tmp/s1.icc" "$tmp/s1.icc" "$tmp/s2.icc" >/dev/null 2>"$tmp/err"
cmp -s "$tmp/out/aab.icc" "$tmp/out/ab.icc" || problem "a shard given twice changed the merge"
grep -qF "holds the same records as" "$tmp/err" || problem "no note for a shard given twice: $(<"$tmp/err")"
"$ICGRID" merge -q -o "$tmp/out/aab.icc" "$tmp/s1.icc" "$tmp/s1.icc" >/dev/null 2>"$tmp/err"
[[ ! -s $tmp/err ]] || problem "-q still wrote to stderr: $(<"$tmp/err")"

# ---- refusals: exit 2, the file and the reason, no output --------------------------
# refused NAME WANT ARGS...: `icgrid merge -o $tmp/bad/out.icc ARGS...`
mkdir "$tmp/bad"
refused() {
    local name=$1 want=$2 status=0
    shift 2
    "$ICGRID" merge -o "$tmp/bad/out.icc" "$@" >"$tmp/stdout" 2>"$tmp/stderr" || status=$?
    [[ $status -eq 2 ]] || problem "$name: exit status $status, expected 2"
    grep -qF -- "$want" "$tmp/stderr" || problem "$name: stderr lacks '$want': $(<"$tmp/stderr")"
    [[ ! -s $tmp/stdout ]] || problem "$name: wrote to stdout: $(<"$tmp/stdout")"
    left=$(find "$tmp/bad" -mindepth 1 -printf '%f ')
    [[ -z $left ]] || problem "$name: output left behind: $left"
}

"$ICGRID" render -vf scenes/checks/quadrics.vf -x 8 -y 8 -aa 0.2 -ab 1 -ad 64 -as 16 -q -o "$tmp/q.exr" \
    --cache-out "$tmp/quadrics.icc" scenes/checks/quadrics.rad
refused "another scene" "$tmp/quadrics.icc: made for another scene than $tmp/s1.icc (scene hash " \
    "$tmp/s1.icc" "$tmp/quadrics.icc"

"$ICGRID" render "${opts[@]}" -x 8 -y 8 -ad 128 -o "$tmp/o.exr" --cache-out "$tmp/ad128.icc" "$scene"
refused "other options" \
    "$tmp/ad128.icc: made with other ambient options than $tmp/s1.icc (-ad 128 in $tmp/ad128.icc, 64 in $tmp/s1.icc)" \
    "$tmp/s1.icc" "$tmp/ad128.icc"

bytes=$(stat -c %s "$tmp/s2.icc")
cp "$tmp/s2.icc" "$tmp/flipped.icc"
printf '\377' | dd of="$tmp/flipped.icc" bs=1 seek=$((100 + 84 * (n2 / 2) + 5)) count=1 conv=notrunc status=none
refused "a flipped byte" "$tmp/flipped.icc: corrupt: CRC-32 " "$tmp/s1.icc" "$tmp/flipped.icc"
head -c $((bytes - 84)) "$tmp/s2.icc" >"$tmp/short.icc"
refused "a truncated shard" "$tmp/short.icc: truncated" "$tmp/s1.icc" "$tmp/short.icc"
cp "$tmp/s2.icc" "$tmp/version.icc"
printf '\007' | dd of="$tmp/version.icc" bs=1 seek=8 count=1 conv=notrunc status=none
refused "a future version" "$tmp/version.icc: format version 7, this icgrid reads version 2" \
    "$tmp/version.icc" "$tmp/s1.icc"
refused "a missing shard" "$tmp/none.icc: cannot open" "$tmp/s1.icc" "$tmp/none.icc"
refused "a scene file" "$scene: not an icgrid cache file (bad magic)" "$tmp/s1.icc" "$scene"
refused "no shards" "no shards given"
refused "an unknown option" "unknown option --frobnicate" --frobnicate "$tmp/s1.icc"

# ---- nothing leaks, good merge or refused (valgrind cannot run a sanitizer build) --
if [[ ${SANITIZED:-0} != 1 ]] && command -v valgrind >/dev/null; then
    # shellcheck disable=SC2054  # the comma belongs to valgrind's option value
    vg=(valgrind -q --leak-check=full --show-leak-kinds=definite,indirect --errors-for-leak-kinds=definite,indirect
        --error-exitcode=99)
    "${vg[@]}" "$ICGRID" merge -q -o "$tmp/out/vg.icc" --stats "$tmp/out/vg.json" "$tmp/s1.icc" "$tmp/s2.icc" \
        "$tmp/s1.icc" >/dev/null || problem "valgrind: the merge exited $?"
    for bad in "$tmp/short.icc" "$tmp/flipped.icc" "$tmp/ad128.icc"; do
        status=0
        "${vg[@]}" "$ICGRID" merge -o "$tmp/bad/out.icc" "$tmp/s1.icc" "$bad" 2>/dev/null || status=$?
        [[ $status -eq 2 ]] || problem "valgrind: merging $bad exited $status, expected 2"
    done
fi

status=0
"$ICGRID" merge "$tmp/s1.icc" >/dev/null 2>"$tmp/stderr" || status=$?
[[ $status -eq 2 ]] && grep -qF "no output file" "$tmp/stderr" || problem "no -o: exit $status, $(<"$tmp/stderr")"
"$ICGRID" merge --help | grep -qF "usage: icgrid merge -o OUT.icc" || problem "--help"

[[ $fail -eq 0 ]]
