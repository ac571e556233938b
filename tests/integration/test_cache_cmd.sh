#!/usr/bin/env bash
# `icgrid cache info|dump|verify`: on a cache file written by a small render,
# and on damaged copies of it, which must give exit status 2 and a message
# naming the file on stderr (docs/CACHE_FORMAT.md).
# Run from the repository root with ICGRID set.
set -euo pipefail

: "${ICGRID:?set ICGRID to the icgrid executable}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-cache-cmd.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail=0

problem() {
    echo "FAIL $*"
    fail=$((fail + 1))
}

# run NAME WANT_STATUS ARGS...: runs `icgrid ARGS...` with stdout and stderr
# in $tmp/stdout and $tmp/stderr; complains unless it exits WANT_STATUS
run() {
    local name=$1 want=$2
    shift 2
    local status=0
    "$ICGRID" "$@" >"$tmp/stdout" 2>"$tmp/stderr" || status=$?
    if [[ $status -ne $want ]]; then
        problem "$name: exit status $status, expected $want"
        sed 's/^/  | /' "$tmp/stderr"
        return 1
    fi
    echo "ok   $name"
}

# expect_in NAME FILE TEXT: FILE contains TEXT
expect_in() {
    if ! grep -qF -- "$3" "$2"; then
        problem "$1: ${2##*/} lacks '$3'"
        sed 's/^/  | /' "$2"
    fi
}

# flip_byte FILE OFFSET: changes one byte in place (plain dd, no rewrite)
flip_byte() {
    local old new
    old=$(od -An -tu1 -j "$2" -N1 "$1" | tr -d ' ')
    new=$(((old ^ 0x5a) & 0xff))
    # shellcheck disable=SC2059  # the octal escape is the point
    printf "\\$(printf '%03o' "$new")" | dd of="$1" bs=1 seek="$2" count=1 conv=notrunc status=none
}

# ---- a cache file from a small render -------------------------------------
icc=$tmp/cornell.icc
run "render --cache-out writes a cache" 0 render -vf scenes/cornell/default.vf -x 16 -y 16 -ab 1 -aa 0.2 -q \
    -o "$tmp/cornell.exr" --cache-out "$icc" scenes/cornell/cornell.rad || exit 1
[[ -f $icc ]] || { problem "render wrote no $icc"; exit 1; }
left=$(find "$tmp" -name '*.tmp.*' -printf '%f ')
[[ -z $left ]] || problem "temporary files left behind: $left"
bytes=$(stat -c %s "$icc")
records=$(((bytes - 104) / 84))
[[ $((104 + 84 * records)) -eq $bytes ]] || problem "$icc: $bytes bytes is not 104 + 84 n"
[[ $records -gt 0 ]] || problem "$icc: no records"

# ---- verify ------------------------------------------------------------------
if run "verify a good file" 0 cache verify "$icc"; then
    [[ $(<"$tmp/stdout") == "$icc: ok, $records records" ]] ||
        problem "verify printed '$(<"$tmp/stdout")', expected '$icc: ok, $records records'"
    [[ ! -s $tmp/stderr ]] || problem "verify of a good file wrote to stderr"
fi

# ---- info ----------------------------------------------------------------------
if run "info" 0 cache info "$icc"; then
    expect_in info "$tmp/stdout" "version 2, header 100 bytes, record 84 bytes"
    expect_in info "$tmp/stdout" "-ab 1 -aa 0.2 "
    expect_in info "$tmp/stdout" "records:      $records"
    expect_in info "$tmp/stdout" "level 0     $records"
    expect_in info "$tmp/stdout" "bytes:        $bytes "
    grep -qE '^scene hash: +[0-9a-f]{16}$' "$tmp/stdout" || problem "info: no 16-digit scene hash"
    grep -qE '^radius: +min [0-9.e+-]+ mean [0-9.e+-]+ max [0-9.e+-]+$' "$tmp/stdout" ||
        problem "info: no radius min/mean/max line"
fi

# ---- dump ----------------------------------------------------------------------
if run "dump" 0 cache dump "$icc"; then
    expect_in dump "$tmp/stdout" "# px py pz nx ny nz Er Eg Eb r0 r1 ux uy uz rgx rgy rgz tgx tgy tgz level"
    lines=$(grep -vc '^#' "$tmp/stdout" || true)
    [[ $lines -eq $records ]] || problem "dump: $lines record lines, expected $records"
    # 21 columns; unit normals, positive radii in order, a unit axis, level 0 (-ab 1)
    bad=$(awk '!/^#/ {
            n = sqrt($4 * $4 + $5 * $5 + $6 * $6); u = sqrt($12 * $12 + $13 * $13 + $14 * $14)
            if (NF != 21 || n < 0.999 || n > 1.001 || $10 <= 0 || $11 < $10 || u < 0.999 || u > 1.001 ||
                $21 != 0 || $7 < 0 || $8 < 0 || $9 < 0)
                print NR ": " $0
          }' "$tmp/stdout" | head -3)
    [[ -z $bad ]] || problem "dump: impossible lines: $bad"
fi

# ---- damaged copies: exit status 2, the file and the reason on stderr -------------
# refused NAME FILE REASON: verify, info and dump all refuse FILE
refused() {
    local name=$1 file=$2 reason=$3 sub
    for sub in verify info dump; do
        if run "$sub: $name" 2 cache "$sub" "$file"; then
            expect_in "$sub: $name" "$tmp/stderr" "icgrid cache: $file: $reason"
            [[ ! -s $tmp/stdout ]] || problem "$sub: $name: wrote to stdout: $(head -c 200 "$tmp/stdout")"
        fi
    done
}

cp "$icc" "$tmp/flipped.icc"
flip_byte "$tmp/flipped.icc" $((100 + 84 * (records / 2) + 37))
refused "a flipped byte" "$tmp/flipped.icc" "corrupt: CRC-32 "

head -c $((bytes - 84)) "$icc" >"$tmp/short.icc"
refused "a truncated file" "$tmp/short.icc" \
    "truncated: the header says $records records ($bytes bytes), the file has $((bytes - 84)) bytes"

cp "$icc" "$tmp/long.icc"
printf 'garbage' >>"$tmp/long.icc"
refused "trailing bytes" "$tmp/long.icc" "trailing garbage: 7 bytes"

cp "$icc" "$tmp/version.icc"
printf '\007' | dd of="$tmp/version.icc" bs=1 seek=8 count=1 conv=notrunc status=none
refused "a future version" "$tmp/version.icc" "format version 7, this icgrid reads version 2"

refused "a scene file" scenes/cornell/cornell.rad "not an icgrid cache file (bad magic)"
refused "a missing file" "$tmp/missing.icc" "cannot open"

# a header value beyond what icgrid render accepts, under a correct CRC-32:
# refused by name and range, quickly (issue 14, defect 7: -ab 2147483647 made
# `cache info` print 2^31 level lines)
# set_i32 FILE OFFSET VALUE: writes a little-endian i32 and recomputes the CRC-32
set_i32() {
    python3 - "$@" <<'PY'
import struct, sys, zlib
path, offset, value = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
b = bytearray(open(path, "rb").read())
b[offset:offset + 4] = struct.pack("<i", value)
b[-4:] = struct.pack("<I", zlib.crc32(bytes(b[:-4])))
open(path, "wb").write(bytes(b))
PY
}
cp "$icc" "$tmp/huge_ab.icc"
set_i32 "$tmp/huge_ab.icc" 40 2147483647
for sub in verify info dump; do
    status=0
    # a bound on the time: before the fix info ran for minutes
    timeout 10 "$ICGRID" cache "$sub" "$tmp/huge_ab.icc" >"$tmp/stdout" 2>"$tmp/stderr" || status=$?
    if [[ $status -ne 2 ]]; then
        problem "$sub: -ab 2147483647: exit status $status (124: still running after 10 s), expected 2"
        continue
    fi
    echo "ok   $sub: -ab 2147483647 refused"
    expect_in "$sub: -ab 2147483647" "$tmp/stderr" \
        "icgrid cache: $tmp/huge_ab.icc: impossible header: -ab 2147483647 is not in 1..100"
    [[ ! -s $tmp/stdout ]] || problem "$sub: -ab 2147483647: printed $(wc -l <"$tmp/stdout") lines"
done
cp "$icc" "$tmp/huge_ad.icc"
set_i32 "$tmp/huge_ad.icc" 52 2000000000
refused "-ad 2000000000" "$tmp/huge_ad.icc" "impossible header: -ad 2000000000 is not in 1..1048576"

# verify of several files: the good ones are reported ok, the status is 2
if run "verify of a good and a bad file" 2 cache verify "$icc" "$tmp/flipped.icc"; then
    expect_in "verify of a good and a bad file" "$tmp/stdout" "$icc: ok, $records records"
    expect_in "verify of a good and a bad file" "$tmp/stderr" "$tmp/flipped.icc: corrupt"
fi

# ---- usage ------------------------------------------------------------------------
if run "--help" 0 cache --help; then
    expect_in "--help" "$tmp/stdout" "usage: icgrid cache info FILE.icc"
fi
run "no subcommand" 2 cache || true
if run "unknown subcommand" 2 cache frobnicate "$icc"; then
    expect_in "unknown subcommand" "$tmp/stderr" "icgrid cache: unknown subcommand 'frobnicate'"
fi
if run "info without a file" 2 cache info; then
    expect_in "info without a file" "$tmp/stderr" "icgrid cache: info takes one FILE"
fi

[[ $fail -eq 0 ]]
