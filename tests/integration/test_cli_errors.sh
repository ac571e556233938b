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

# inline commands: a program is refused unless --allow-commands is given,
# and even then it runs without a shell (the ';' is cat's argument)
printf 'void plastic grey 0 0 5 .5 .5 .5 0 0\ngrey sphere s 0 0 4 0 0 -3 1\n' >"$tmp/part.rad"
printf '!cat %s\n' "$tmp/part.rad" >"$tmp/program.rad"
printf '!cat %s;touch %s\n' "$tmp/part.rad" "$tmp/touched" >"$tmp/shell.rad"
expect_error "a program in a scene without --allow-commands" \
    "inline command '!cat' is not built into icgrid" -vp 0 0 0 -vd 0 0 -1 -vu 0 1 0 "$tmp/program.rad"
if "$ICGRID" render -x 8 -y 8 -q --allow-commands -vp 0 0 0 -vd 0 0 -1 -vu 0 1 0 -o "$tmp/allowed.exr" "$tmp/program.rad"; then
    echo "ok   a program in a scene with --allow-commands"
else
    echo "FAIL a program in a scene with --allow-commands did not render"
    fail=$((fail + 1))
fi
expect_error "shell syntax with --allow-commands" \
    "';' in an inline command" --allow-commands -vp 0 0 0 -vd 0 0 -1 -vu 0 1 0 "$tmp/shell.rad"
if [[ -e $tmp/touched ]]; then
    echo "FAIL a shell ran the scene's command"
    fail=$((fail + 1))
fi

[[ $fail -eq 0 ]]
