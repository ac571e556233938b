#!/usr/bin/env bash
# Integration tests of the icgrid executable, run from the repository root
# with ICGRID set to it (`make integration` does both):
#
#  1. every malformed scene tests/bad/NAME.rad must make `icgrid render` fail
#     with exit status 2, a message on stderr containing the text of
#     tests/bad/NAME.expect (it starts "NAME.rad:LINE: ..."; the message
#     itself starts with the path given, tests/bad/NAME.rad), and no output
#     file, not even a temporary one;
#  2. every tests/integration/test_*.sh must exit 0 (each gets ICGRID too).
#
# Prints the failures, then one line "integration: N passed, N failed", and
# exits non-zero when any failed.  VERBOSE=1 also names every case passed.
set -euo pipefail

if [[ -z ${ICGRID:-} ]]; then
    echo "run-integration.sh: set ICGRID to the icgrid executable (make integration does)" >&2
    exit 2
fi
if [[ $ICGRID != /* ]]; then
    ICGRID=$PWD/$ICGRID
fi
if [[ ! -x $ICGRID ]]; then
    echo "run-integration.sh: $ICGRID is not an executable" >&2
    exit 2
fi
export ICGRID
cd "$(dirname "${BASH_SOURCE[0]}")/.."

# A case that hangs fails instead of stalling the run.
case_timeout=${CASE_TIMEOUT:-30}
script_timeout=${SCRIPT_TIMEOUT:-120}

tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-integration.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

pass=0
fail=0

passed() {
    pass=$((pass + 1))
    if [[ ${VERBOSE:-0} == 1 ]]; then
        echo "ok   $1"
    fi
}

failed() {
    fail=$((fail + 1))
    echo "FAIL $1"
}

# ---- 1. the malformed-input corpus ---------------------------------------
for rad in tests/bad/*.rad; do
    name=${rad##*/}
    name=${name%.rad}
    expect_file=tests/bad/$name.expect
    if [[ ! -f $expect_file ]]; then
        failed "bad/$name: $expect_file is missing"
        continue
    fi
    want=$(<"$expect_file")
    out=$tmp/out
    rm -rf "$out"
    mkdir "$out"
    status=0
    timeout "$case_timeout" "$ICGRID" render -vf scenes/cornell/default.vf -x 8 -y 8 -q \
        -o "$out/x.exr" "$rad" >"$tmp/stdout" 2>"$tmp/stderr" || status=$?
    problems=()
    if [[ $status -eq 124 ]]; then
        problems+=("timed out after ${case_timeout} s")
    elif [[ $status -ne 2 ]]; then
        problems+=("exit status $status, expected 2")
    fi
    if ! grep -qF -- "$want" "$tmp/stderr"; then
        problems+=("stderr does not contain: $want")
    fi
    left=$(find "$out" -mindepth 1 -printf '%f ')
    if [[ -n $left ]]; then
        problems+=("output left behind: $left")
    fi
    if [[ ${#problems[@]} -eq 0 ]]; then
        passed "bad/$name"
    else
        failed "bad/$name"
        for p in "${problems[@]}"; do
            echo "       $p"
        done
        echo "       stderr was:"
        head -c 2000 "$tmp/stderr" | sed 's/^/         | /'
    fi
done

# ---- 2. the test scripts -------------------------------------------------
for script in tests/integration/test_*.sh; do
    [[ -e $script ]] || continue
    name=${script##*/}
    name=${name%.sh}
    status=0
    # a script may ask for longer (a line "# timeout: SECONDS"), and under
    # the sanitizers, whose builds run several times slower, it gets twice that
    limit=$(sed -n 's/^# timeout: \([0-9][0-9]*\)$/\1/p' "$script" | head -n 1)
    limit=${limit:-$script_timeout}
    [[ ${SANITIZED:-0} == 1 ]] && limit=$((2 * limit))
    timeout "$limit" bash "$script" >"$tmp/log" 2>&1 || status=$?
    if [[ $status -eq 0 ]]; then
        passed "integration/$name"
    else
        if [[ $status -eq 124 ]]; then
            failed "integration/$name (timed out after ${limit} s)"
        else
            failed "integration/$name (exit status $status)"
        fi
        tail -n 30 "$tmp/log" | sed 's/^/       | /'
    fi
done

echo "integration: $pass passed, $fail failed"
[[ $fail -eq 0 ]]
