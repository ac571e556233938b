#!/usr/bin/env bash
# Command-line mistakes around the scene files: each must fail with exit
# status 2, a message naming the problem, and no output file.
# Run from the repository root with ICGRID set.
set -euo pipefail

: "${ICGRID:?set ICGRID to the icgrid executable}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-cli.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/out"
fail=0

# expect_error NAME TEXT ARGS...: `icgrid render ARGS... -o OUT` exits 2 with
# TEXT on stderr and writes nothing
expect_error() {
    local name=$1 want=$2
    shift 2
    local status=0
    "$ICGRID" render -x 8 -y 8 -q "$@" -o "$tmp/out/x.exr" >/dev/null 2>"$tmp/stderr" || status=$?
    local problems=""
    [[ $status -eq 2 ]] || problems+=" exit status $status, expected 2;"
    grep -qF -- "$want" "$tmp/stderr" || problems+=" stderr lacks '$want';"
    [[ -z $(find "$tmp/out" -mindepth 1 -print -quit) ]] || problems+=" output left behind;"
    if [[ -n $problems ]]; then
        echo "FAIL $name:$problems"
        sed 's/^/  | /' "$tmp/stderr"
        fail=$((fail + 1))
    else
        echo "ok   $name"
    fi
    rm -rf "$tmp/out"
    mkdir "$tmp/out"
}

vf=scenes/cornell/default.vf
expect_error "missing scene file" \
    "tests/bad/does-not-exist.rad: cannot open" -vf "$vf" tests/bad/does-not-exist.rad
expect_error "missing mesh file on the command line" \
    "tests/bad/does-not-exist.obj: cannot open mesh" -vf "$vf" tests/bad/does-not-exist.obj
expect_error "a bad file after a good one names the bad one" \
    "tests/bad/unknown_type.rad:3: unknown type 'frobnicate'" -vf "$vf" scenes/cornell/cornell.rad tests/bad/unknown_type.rad
expect_error "no scene file" \
    "no scene files given" -vf "$vf"
expect_error "missing view file" \
    "tests/bad/does-not-exist.vf: cannot open view file" -vf tests/bad/does-not-exist.vf scenes/cornell/cornell.rad
expect_error "specular sampling that is no number" \
    "-ss: 'lots' is not a number from 0 to 1000" -ss lots -vf "$vf" scenes/cornell/cornell.rad
expect_error "negative specular sampling" \
    "-ss: '-1' is not a number from 0 to 1000" -ss -1 -vf "$vf" scenes/cornell/cornell.rad

expect_error "specular threshold above 1" \
    "-st: '2' is not a fraction from 0 to 1" -st 2 -vf "$vf" scenes/cornell/cornell.rad

[[ $fail -eq 0 ]]
