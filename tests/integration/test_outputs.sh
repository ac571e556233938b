#!/usr/bin/env bash
# timeout: 60
# Outputs that are not plain new files (issue 14, defects 1 and 8): a device
# is written through and stays a device (a private node when we may make
# one, and /dev/null itself, which must stay a character device); a symlink
# stays a link and its target gets the frame; a folder at -o or --cache-out
# is refused (exit 2) before the scene is even rendered; and when one output
# cannot be written, none of the others reaches its final name.
# Run from the repository root with ICGRID set.
set -euo pipefail

: "${ICGRID:?set ICGRID to the icgrid executable}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-outputs.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail=0

problem() {
    echo "FAIL $*"
    fail=$((fail + 1))
}

scene=(-vf scenes/cornell/default.vf -x 8 -y 8 -q scenes/cornell/cornell.rad)

# render NAME WANT_STATUS ARGS...: `icgrid render` with the tiny scene
render() {
    local name=$1 want=$2
    shift 2
    local status=0
    "$ICGRID" render "${scene[@]}" "$@" >"$tmp/stdout" 2>"$tmp/stderr" || status=$?
    if [[ $status -ne $want ]]; then
        problem "$name: exit status $status, expected $want"
        sed 's/^/  | /' "$tmp/stderr"
        return 1
    fi
}

# no_temporaries NAME FOLDER: nothing named *.tmp.* left in FOLDER
no_temporaries() {
    local left
    left=$(find "$2" -name '*.tmp.*' -printf '%f ')
    [[ -z $left ]] || problem "$1: temporaries left: $left"
}

# a device node of our own (root only), then the system's /dev/null
if mknod "$tmp/null" c 1 3 2>/dev/null; then
    if render "own device" 0 -o "$tmp/null" --stats "$tmp/null"; then
        [[ -c $tmp/null ]] || problem "own device: $tmp/null is no longer a character device"
        echo "ok   own device"
    fi
fi
if [[ -c /dev/null ]]; then
    if render "/dev/null" 0 -o /dev/null --png /dev/null; then
        echo "ok   /dev/null"
    fi
    [[ -c /dev/null ]] || problem "/dev/null is no longer a character device"
fi

# a symlink: the link stays, its target gets the frame
mkdir "$tmp/frames"
ln -s frames/real.exr "$tmp/link.exr"
if render "symlink" 0 -o "$tmp/link.exr"; then
    if [[ ! -L $tmp/link.exr ]]; then
        problem "symlink: $tmp/link.exr is no longer a link"
    elif [[ ! -s $tmp/frames/real.exr ]]; then
        problem "symlink: its target frames/real.exr was not written"
    else
        echo "ok   symlink"
    fi
fi
no_temporaries symlink "$tmp"

# a folder at -o or --cache-out: exit 2, before anything is rendered
mkdir "$tmp/out.exr" "$tmp/cache.icc"
for args in "-o $tmp/out.exr" "-o $tmp/ok.exr --cache-out $tmp/cache.icc"; do
    # shellcheck disable=SC2086 # the words of $args are meant apart
    start=$(date +%s%N)
    if render "folder ($args)" 2 $args -ab 1 -aa 0.2 -ad 64 -as 0 -x 64 -y 64; then
        ms=$((($(date +%s%N) - start) / 1000000))
        if ! grep -q "is a folder" "$tmp/stderr"; then
            problem "folder ($args): message does not say 'is a folder':"
            sed 's/^/  | /' "$tmp/stderr"
        elif [[ -e $tmp/ok.exr ]]; then
            problem "folder ($args): the other output $tmp/ok.exr was written"
        else
            echo "ok   folder ($args) refused in $ms ms"
        fi
    fi
    no_temporaries "folder ($args)" "$tmp"
done

# --stats unwritable after a valid -o: the frame must not appear either
if render "--stats in a missing folder" 2 -o "$tmp/first.exr" --stats "$tmp/nowhere/stats.json"; then
    [[ ! -e $tmp/first.exr ]] && echo "ok   --stats in a missing folder" ||
        problem "--stats in a missing folder: the frame $tmp/first.exr appeared"
fi
# the folder is writable when checked, the stats file cannot be written when
# the outputs are: a full device (a private node, root only)
if mknod "$tmp/full" c 1 7 2>/dev/null; then
    if render "--stats on a full device" 1 -o "$tmp/second.exr" --png "$tmp/second.png" --stats "$tmp/full"; then
        if [[ -e $tmp/second.exr || -e $tmp/second.png ]]; then
            problem "--stats on a full device: the other outputs appeared: $(ls "$tmp" | grep second)"
        else
            echo "ok   --stats on a full device: no other output"
        fi
    fi
fi
no_temporaries "--stats" "$tmp"

[[ -c /dev/null ]] || problem "/dev/null is no longer a character device"
if [[ $fail -ne 0 ]]; then
    echo "$fail failed"
    exit 1
fi
