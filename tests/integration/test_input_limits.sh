#!/usr/bin/env bash
# Inputs that are not what they claim to be, and scenes too big to read
# (issue 14, defects 6 and 11): each must fail with exit status 2 and a
# message saying what is wrong, quickly and in little memory.
#  - a device (/dev/zero) or FIFO as a scene, an !xform target, a .cal file
#    or a view file: refused before a byte is read ("not a regular file");
#  - a folder as a scene, !xform target, -vf, -af, --cache-in, cache, merge,
#    diff, bfm, keyframes or path input: "is a folder, not a ...";
#  - an include bomb (12 levels, each including the next 4 times) stops at
#    the primitive or byte cap, the default ones too (each read costs at
#    least 4 KiB), naming the option that raises it, and a smaller bomb
#    renders once the cap is raised;
#  - a binary file as a scene or view file: "binary data", and stderr stays
#    short and printable (its bytes are never echoed).
# Every run is bounded by `timeout` and, where the build allows it (not
# under AddressSanitizer, which needs terabytes of address space), by
# `ulimit -v`, so a regression fails instead of eating the machine.
# Run from the repository root with ICGRID set.
set -euo pipefail

: "${ICGRID:?set ICGRID to the icgrid executable}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-limits.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail=0

memory_kb=2000000 # 2 GB of address space: plenty for these small renders
if (ulimit -v "$memory_kb" && "$ICGRID" --help >/dev/null 2>&1) 2>/dev/null; then
    limit_memory=1
else
    limit_memory=0
fi

# bounded SECONDS command...: the command under the time (and memory) limit
bounded() {
    local seconds=$1
    shift
    if [[ $limit_memory == 1 ]]; then
        (ulimit -v "$memory_kb" && exec timeout "$seconds" "$@")
    else
        timeout "$seconds" "$@"
    fi
}

# expect NAME STATUS TEXT SECONDS command...: exit status and text on stderr
expect() {
    local name=$1 want=$2 text=$3 seconds=$4 status=0
    shift 4
    bounded "$seconds" "$@" >"$tmp/stdout" 2>"$tmp/stderr" || status=$?
    local problems=""
    [[ $status -ne 124 ]] || problems+=" timed out after $seconds s;"
    [[ $status -eq $want ]] || problems+=" exit status $status, expected $want;"
    if [[ -n $text ]] && ! grep -qF -- "$text" "$tmp/stderr"; then
        problems+=" stderr lacks '$text';"
    fi
    if [[ -n $problems ]]; then
        echo "FAIL $name:$problems"
        head -c 1500 "$tmp/stderr" | sed 's/^/  | /'
        fail=$((fail + 1))
    else
        echo "ok   $name"
    fi
}

# stderr_clean NAME: the last stderr is short and holds printable text only
stderr_clean() {
    local name=$1 bytes
    bytes=$(wc -c <"$tmp/stderr")
    if [[ $bytes -gt 400 ]] || LC_ALL=C grep -q '[^[:print:]]' "$tmp/stderr" ||
        [[ $(tr -d '\n' <"$tmp/stderr" | LC_ALL=C tr -d '[:print:]' | wc -c) -ne 0 ]]; then
        echo "FAIL $name: stderr is $bytes bytes or holds unprintable bytes"
        head -c 400 "$tmp/stderr" | od -c | head -n 8 | sed 's/^/  | /'
        fail=$((fail + 1))
    else
        echo "ok   $name: stderr short and printable"
    fi
}

view=(-vp 0 0 0 -vd 0 0 -1 -vu 0 1 0 -x 8 -y 8 -q)
render=("$ICGRID" render "${view[@]}" -o "$tmp/x.exr") # then the options and scenes
printf 'void plastic grey 0 0 5 .5 .5 .5 0 0\ngrey sphere s 0 0 4 0 0 -3 1\n' >"$tmp/ok.rad"
mkdir "$tmp/folder" "$tmp/frames" "$tmp/frames/frame_0001.exr" "$tmp/frames/frame_0002.exr"
printf -- '-vp 0 0 0 -vd 0 0 -1 -vu 0 1 0\n-vp 0 0 1 -vd 0 0 -1 -vu 0 1 0\n' >"$tmp/walk.vf"

# ---- not regular files ---------------------------------------------------
expect "/dev/zero as a scene" 2 "/dev/zero: not a regular file" 5 "${render[@]}" /dev/zero
printf '!xform /dev/zero\n' >"$tmp/xzero.rad"
expect "/dev/zero as an !xform target" 2 "/dev/zero: not a regular file" 5 "${render[@]}" "$tmp/xzero.rad"
printf 'void brightfunc p 2 f /dev/zero 0 0\np plastic m 0 0 5 .5 .5 .5 0 0\nm sphere s 0 0 4 0 0 -3 1\n' \
    >"$tmp/calzero.rad"
expect "/dev/zero as a .cal file" 2 "/dev/zero: not a regular file" 5 "${render[@]}" "$tmp/calzero.rad"
mkfifo "$tmp/fifo.rad"
expect "a FIFO as a scene" 2 "fifo.rad: not a regular file" 5 "${render[@]}" "$tmp/fifo.rad"
expect "/dev/zero as a view file" 2 "/dev/zero: not a regular file" 5 \
    "$ICGRID" render -vf /dev/zero -x 8 -y 8 -q -o "$tmp/x.exr" "$tmp/ok.rad"

# ---- folders -------------------------------------------------------------
expect "a folder as a scene" 2 "folder: is a folder, not a scene file" 5 "${render[@]}" "$tmp/folder"
printf '!xform %s\n' "$tmp/folder" >"$tmp/xfolder.rad"
expect "a folder as an !xform target" 2 "folder: is a folder, not a scene file" 5 "${render[@]}" "$tmp/xfolder.rad"
expect "a folder as -vf" 2 "folder: is a folder, not a view file" 5 \
    "$ICGRID" render -vf "$tmp/folder" -x 8 -y 8 -q -o "$tmp/x.exr" "$tmp/ok.rad"
# -af is read and written: the output check (atomicfile) speaks first
expect "a folder as -af" 2 "folder: is a folder" 5 "${render[@]}" -ab 1 -af "$tmp/folder" "$tmp/ok.rad"
expect "a folder as --cache-in" 2 "folder: is a folder, not a cache file" 5 \
    "${render[@]}" -ab 1 --cache-in "$tmp/folder" "$tmp/ok.rad"
expect "a folder to cache info" 2 "folder: is a folder, not a cache file" 5 "$ICGRID" cache info "$tmp/folder"
expect "a folder to merge" 2 "folder: is a folder, not a cache file" 5 \
    "$ICGRID" merge -o "$tmp/m.icc" "$tmp/folder"
expect "a folder to diff" 2 "folder: is a folder, not an image" 5 "$ICGRID" diff "$tmp/folder" "$tmp/folder"
expect "a folder to bfm" 2 "frame_0001.exr: is a folder, not an image" 5 \
    "$ICGRID" bfm "$tmp/frames/frame_0001.exr" "$tmp/frames/frame_0002.exr"
expect "a folder to keyframes" 2 "folder: is a folder, not a view file" 5 "$ICGRID" keyframes -n 2 "$tmp/folder"
expect "a folder to path" 2 "folder: is a folder, not a view file" 5 "$ICGRID" path --frames 3 "$tmp/folder"

# ---- binary files --------------------------------------------------------
head -c 65536 /dev/urandom | tr -d '\000' >"$tmp/noise.bin"
expect "a binary view file" 2 "noise.bin: not a view file (binary data)" 5 \
    "$ICGRID" render -vf "$tmp/noise.bin" -x 8 -y 8 -q -o "$tmp/x.exr" "$tmp/ok.rad"
stderr_clean "a binary view file"
expect "a binary file as a scene" 2 "noise.bin: not a scene file (binary data)" 5 "${render[@]}" "$tmp/noise.bin"
stderr_clean "a binary file as a scene"
head -c 65536 /dev/urandom >"$tmp/nul.bin"
expect "a binary file with NUL bytes as a scene" 2 "nul.bin: not a scene file" 5 "${render[@]}" "$tmp/nul.bin"
stderr_clean "a binary file with NUL bytes as a scene"
printf '!xform %s\n' "$tmp/noise.bin" >"$tmp/xnoise.rad"
expect "a binary file as an !xform target" 2 "noise.bin: not a scene file (binary data)" 5 "${render[@]}" "$tmp/xnoise.rad"
stderr_clean "a binary file as an !xform target"
# text with a few stray control bytes is still text: the parse error quotes
# the word, its unprintable bytes replaced
printf 'void plastic grey 0 0 5 .5 .5 .5 0 0\ngrey sphere s 0 0 4 0 0 -3 \033[31m\001\n' >"$tmp/stray.rad"
expect "a scene with control bytes in a word" 2 "stray.rad:2: sphere s: real argument 4 is not a number" 5 \
    "${render[@]}" "$tmp/stray.rad"
stderr_clean "a scene with control bytes in a word"

# ---- include bombs -------------------------------------------------------
# bomb DIR LEVELS: DIR/top.rad includes l1.rad, and each level the next 4
# times; the last level is one sphere, so 4^(LEVELS-1) spheres in all
bomb() {
    local dir=$1 levels=$2 i
    mkdir -p "$dir"
    printf 'void plastic grey 0 0 5 .5 .5 .5 0 0\n!xform l1.rad\n' >"$dir/top.rad"
    for ((i = 1; i < levels; i++)); do
        printf '!xform l%d.rad\n' $((i + 1)) $((i + 1)) $((i + 1)) $((i + 1)) >"$dir/l$i.rad"
    done
    printf 'grey sphere s 0 0 4 0 0 -3 .01\n' >"$dir/l$levels.rad"
}
bomb "$tmp/big" 12
expect "a 12-level include bomb at --max-primitives 100000" 2 \
    "more than 100000 primitives (--max-primitives" 10 "${render[@]}" --max-primitives 100000 "$tmp/big/top.rad"
expect "a 12-level include bomb at --max-scene-bytes 1000000" 2 \
    "more than 1000000 bytes (--max-scene-bytes" 10 "${render[@]}" --max-scene-bytes 1000000 "$tmp/big/top.rad"
# at the default caps too: every read costs at least 4 KiB, so its 5.6
# million reads meet the 4 GiB cap after a million (about 5 s, 60 MB)
expect "a 12-level include bomb at the default caps" 2 "more than 4294967296 bytes (--max-scene-bytes" 60 \
    "${render[@]}" "$tmp/big/top.rad"
expect "prepass takes the caps too" 2 "more than 100000 primitives (--max-primitives" 10 \
    "$ICGRID" prepass "${view[@]}" -ab 1 --max-primitives 100000 --cache-out "$tmp/s.icc" "$tmp/big/top.rad"
expect "path --check takes the caps too" 2 "more than 100000 primitives (--max-primitives" 10 \
    "$ICGRID" path --max-primitives 100000 --check "$tmp/walk.vf" "$tmp/big/top.rad"
bomb "$tmp/small" 6 # 1024 spheres and a material: 1025 primitives, about 52 kB read
expect "a small bomb over a low primitive cap" 2 "more than 1000 primitives (--max-primitives" 10 \
    "${render[@]}" --max-primitives 1000 "$tmp/small/top.rad"
expect "the small bomb with the cap raised" 0 "" 10 "${render[@]}" --max-primitives 2000 "$tmp/small/top.rad"
expect "a small bomb over a low byte cap" 2 "more than 10000 bytes (--max-scene-bytes" 10 \
    "${render[@]}" --max-scene-bytes 10000 "$tmp/small/top.rad"
expect "the small bomb with the byte cap raised" 0 "" 10 "${render[@]}" --max-scene-bytes 10000000 "$tmp/small/top.rad"
expect "the small bomb with the default caps" 0 "" 10 "${render[@]}" "$tmp/small/top.rad"
expect "a cap that is no number" 2 "--max-primitives: 'lots' is not" 5 "${render[@]}" --max-primitives lots "$tmp/ok.rad"

# the pipeline passes the caps on to its jobs with their one value each
# shellcheck source=scripts/grid/lib/common.sh
. scripts/grid/lib/common.sh
for o in --max-scene-bytes --max-primitives; do
    if [[ $(opt_arity "$o") == 1 ]]; then
        echo "ok   the pipeline knows $o takes one value"
    else
        echo "FAIL the pipeline's opt_arity gives $o $(opt_arity "$o") values, not 1"
        fail=$((fail + 1))
    fi
done

[[ $fail -eq 0 ]]
