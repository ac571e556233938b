#!/usr/bin/env bash
# scripts/radiance/testsuite.sh: which scenes of Radiance's own render test
# suite icgrid loads, and for those it does not, the first thing it refuses
# (docs/RADIANCE.md, "Radiance's render test suite"). Each .rif's
# `materials=` and `scene=` files are loaded as `rad` would hand them to
# oconv, from the suite's folder, and rendered at 8 x 8 to check the load.
#   scripts/radiance/testsuite.sh [SUITE_DIR]   (default ../shared/radiance-tests)
# env: ICGRID (default bin/icgrid). Prints a Markdown table.
set -euo pipefail
cd "$(dirname "$0")/../.."
icgrid=$(realpath "${ICGRID:-bin/icgrid}")
suite=${1:-../shared/radiance-tests}
[[ -d $suite ]] || { echo "testsuite.sh: no suite at $suite" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# a copy, so the scene list can be written beside the scene files: a .rif
# names files and quoted inline commands ("!xform -m gold ./vase.rad")
cp -r "$suite" "$tmp/suite"
echo "| test | what it tests (README.txt) | icgrid |"
echo "|---|---|---|"
for rif in "$tmp"/suite/*.rif; do
    name=$(basename "$rif")
    what=$(awk -v n="$name" '$1 == n { $1 = ""; sub(/^ +/, ""); print; exit }' "$tmp/suite/README.txt")
    # every materials= and scene= value, continuation lines joined, as one
    # .rad: a file becomes !xform FILE, a quoted command stays a command
    python3 - "$rif" >"$tmp/suite/_scene.rad" <<'PY'
import re, shlex, sys
text = open(sys.argv[1]).read().replace("\\\n", " ")
for line in text.splitlines():
    m = re.match(r"\s*(materials|scene)\s*=(.*)", line)
    if not m:
        continue
    for word in shlex.split(m.group(2)):
        print(word if word.startswith("!") else "!xform " + word)
PY
    status=0
    msg=$(cd "$tmp/suite" && "$icgrid" render -x 8 -y 8 -aa 0 -vp 0 0 1 -vd 1 0 0 -q -o "$tmp/x.exr" _scene.rad 2>&1) ||
        status=$?
    if ((status == 0)); then
        result="loads"
    else
        result="refused: $(head -n 1 <<<"$msg" | sed 's/^icgrid render: //; s/|/\\|/g' | cut -c1-150)"
    fi
    echo "| \`${name%.rif}\` | $what | $result |"
done
