#!/usr/bin/env bash
# timeout: 240
# scripts/radiance-suite.sh (Radiance's own render tests, docs/RADIANCE.md):
#
#  1. --quick --check on the suite: every case of
#     tests/radiance/suite-expected-load.txt loads and renders within 5% of
#     rpict's mean luminance;
#  2. a case needing a missing file is a "missing input" row, one icgrid
#     does not load a row naming why, and neither stops the run (exit 0);
#  3. on tests/radiance/suite-fixture (a room icgrid loads): the row of a
#     loaded case has both means, a ratio within 5% and both times; --check
#     passes, and fails when an expected case does not load.
#
# Needs ICGRID and TOOLS (make integration sets both); skipped, with a
# message, only when Radiance (pyradiance) is not installed.
set -euo pipefail

: "${ICGRID:?set ICGRID to the icgrid executable}" "${TOOLS:?set TOOLS to the folder of imgcmp}"
export ICGRID TOOLS
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
if ! python3 -c 'import pyradiance' 2>/dev/null; then
    echo "test_radiance_suite: skipped, pyradiance is not installed (./scripts/deps.sh --test)"
    exit 0
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-radiance-suite.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail=0
# shellcheck source=tests/integration/check.sh
. tests/integration/check.sh

bad() {
    echo "FAIL $*"
    fail=$((fail + 1))
}

suite=scripts/radiance-suite.sh
fixture=tests/radiance/suite-fixture

# Radiance's suite is data beside the repository (../shared/radiance-tests,
# or RADIANCE_SUITE), not part of it: where it is absent, parts 1 and 2 are
# skipped, saying so, and the fixture of part 3 still runs.
real_suite=${RADIANCE_SUITE:-../shared/radiance-tests}
if [[ -d $real_suite ]]; then
    # ---- 1. the expected cases of the real suite ---------------------------------
    check "--quick --check" 0 "| rif | view | icgrid loads |" "$suite" --quick --check --suite "$real_suite" \
        --out "$tmp/quick.md"
    [[ -s $tmp/quick.md ]] || bad "--quick wrote no $tmp/quick.md"

    # ---- 2. rows that do not load do not stop the run ----------------------------
    check "a missing input and a refused scene" 0 "" "$suite" --quick --suite "$real_suite" --out "$tmp/rows.md" \
        --only "prism1 fish" --only "wgmdf def" --only "nosuch def"
    grep -qE '^\| prism1 \| fish \| missing input: vase\.rtm' "$tmp/rows.md" || bad "no missing-input row for prism1 fish"
    grep -qE '^\| wgmdf \| def \| no: .+ \| - \| [0-9.e+-]+ \|' "$tmp/rows.md" ||
        bad "wgmdf def: no row of icgrid's refusal and rpict's mean"
    grep -qE '^\| nosuch \| def \| not run \|.*\| no nosuch\.rif in the suite \|$' "$tmp/rows.md" ||
        bad "no row for an unknown rif"
else
    echo "test_radiance_suite: Radiance's suite is not at $real_suite (set RADIANCE_SUITE): parts 1 and 2 skipped"
fi

# ---- 3. a loaded case, and --check ------------------------------------------------
echo "room def" >"$tmp/expected.txt"
check "fixture --check" 0 "within 5%" "$suite" --quick --check --suite "$fixture" --expected "$tmp/expected.txt" \
    --only "room def" --out "$tmp/room.md"
num='[0-9][0-9.e+-]*'
grep -qE "^\| room \| def \| yes \| $num \| $num \| $num \| $num \| $num \| $num \| within 5% \|$" "$tmp/room.md" ||
    bad "room def: the row lacks both means, ratio, RMSE and times: $(grep '^| room' "$tmp/room.md" || true)"
echo "odd def" >>"$tmp/expected.txt"
check "fixture --check, an expected case that does not load" 1 "odd def is in expected.txt but does not load" \
    "$suite" --quick --check --suite "$fixture" --expected "$tmp/expected.txt" --out "$tmp/room2.md"
check "bad option" 2 "unknown option" "$suite" --frobnicate

if ((fail)); then
    echo "radiance suite: $fail failed"
    exit 1
fi
echo "radiance suite: ok"
