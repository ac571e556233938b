#!/usr/bin/env bash
# icgrid prepass, pass 1 for one keyframe: the stop rule (ratio 0 stops right
# after --base-rays, an unreachable ratio traces every pixel, the default
# stops at 10:1 or at the last pixel), the shard is a valid cache a pass-2
# render can read, the preview is a PNG, and bad calls exit 2.
set -euo pipefail

: "${ICGRID:?set ICGRID to the icgrid executable}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-prepass.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail=0
json() { grep -o "\"$2\": [^,}]*" "$1" | head -1 | sed 's/.*: //; s/"//g'; }
scene=scenes/checks/indirect.rad
common=(-vf scenes/checks/indirect.vf -x 48 -y 48 -ab 1 -aa 0.2 -ad 64 -as 16 -q)

"$ICGRID" prepass "${common[@]}" --stop-ratio 0 --base-rays 200 --cache-out "$tmp/a.icc" --stats "$tmp/a.json" $scene
traced=$(json "$tmp/a.json" pixels_traced)
if [[ $(json "$tmp/a.json" stopped) != "ratio reached" || $traced -lt 200 || $traced -gt 264 ]]; then
    echo "FAIL ratio 0: expected a stop soon after 200 rays, traced $traced pixels ($(json "$tmp/a.json" stopped))"
    fail=$((fail + 1))
fi
"$ICGRID" prepass "${common[@]}" --stop-ratio 1e9 --cache-out "$tmp/b.icc" --stats "$tmp/b.json" $scene
if [[ $(json "$tmp/b.json" stopped) != "every pixel traced" ||
      $(json "$tmp/b.json" pixels_traced) -ne $(json "$tmp/b.json" pixels) ]]; then
    echo "FAIL unreachable ratio: expected every pixel traced"
    fail=$((fail + 1))
fi
"$ICGRID" prepass "${common[@]}" --cache-out "$tmp/c.icc" --stats "$tmp/c.json" --preview "$tmp/c.png" \
    -o "$tmp/c.exr" $scene
if [[ $(json "$tmp/c.json" stopped) == "ratio reached" ]] &&
    ! awk -v r="$(json "$tmp/c.json" ratio)" 'BEGIN { exit !(r >= 10) }'; then
    echo "FAIL default ratio: stopped at $(json "$tmp/c.json" ratio), below 10"
    fail=$((fail + 1))
fi
if [[ $(od -An -tx1 -N4 "$tmp/c.png" | tr -d ' \n') != 89504e47 ]]; then
    echo "FAIL --preview: not a PNG"
    fail=$((fail + 1))
fi
"$ICGRID" cache verify "$tmp/c.icc" >/dev/null || { echo "FAIL the shard does not verify"; fail=$((fail + 1)); }
"$ICGRID" render "${common[@]}" --cache-in "$tmp/c.icc" -o "$tmp/p2.exr" --stats "$tmp/p2.json" $scene
if [[ $(json "$tmp/p2.json" records_base) -ne $(json "$tmp/c.json" records) ]]; then
    echo "FAIL pass 2 did not read the shard's $(json "$tmp/c.json" records) records"
    fail=$((fail + 1))
fi

expect2() { # expect2 TEXT args...: exit status 2 and TEXT on stderr
    local text=$1 status=0
    shift
    "$ICGRID" prepass "$@" 2>"$tmp/err" || status=$?
    if [[ $status -ne 2 ]] || ! grep -qF -- "$text" "$tmp/err"; then
        echo "FAIL prepass $*: exit $status, expected 2 and '$text'"
        sed 's/^/  | /' "$tmp/err"
        fail=$((fail + 1))
    fi
}
expect2 "no shard file: give --cache-out" "${common[@]}" $scene
expect2 "needs -aa > 0 and -ab > 0" "${common[@]}" -aa 0 --cache-out "$tmp/x.icc" $scene
expect2 "unknown option -af" "${common[@]}" -af "$tmp/x.icc" --cache-out "$tmp/x.icc" $scene
expect2 "--stop-ratio: 'many' is not" "${common[@]}" --stop-ratio many --cache-out "$tmp/x.icc" $scene
[[ ! -e $tmp/x.icc ]] || { echo "FAIL a refused prepass wrote $tmp/x.icc"; fail=$((fail + 1)); }
[[ $fail -eq 0 ]]
