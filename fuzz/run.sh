#!/usr/bin/env bash
# Runs the libFuzzer harnesses that `make fuzz-build` made (docs/RELIABILITY.md).
#   fuzz/run.sh run BUILD NAME       fuzz NAME for FUZZ_SECONDS (default 60) on
#                                    fuzz/corpus/NAME; new inputs and findings go
#                                    to BUILD/out/NAME/ (FUZZ_OUT), never to the
#                                    committed corpus; a finding fails and names
#                                    its reproducer
#   fuzz/run.sh regress BUILD NAME...  every file of fuzz/regressions/NAME/ and
#                                    fuzz/corpus/NAME/ through NAME once
# Exits non-zero on a crash, hang, leak or sanitizer report.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

mode=${1:?usage: fuzz/run.sh run|regress BUILD NAME...}
build=${2:?usage: fuzz/run.sh run|regress BUILD NAME...}
shift 2

# The longest input of each format: a scene or a view file is text of a
# few lines to a few KiB, a tiny .icc or image a few hundred bytes; these
# leave room to grow without letting one input take long.
max_len() {
    case $1 in
        scene) echo 65536 ;;
        view) echo 16384 ;;
        cache) echo 65536 ;;
        exr | rgbe) echo 32768 ;;
        *) echo 4096 ;;
    esac
}

# A hang is 10 s on one input; 2 GB of memory is a finding too.
common=(-timeout=10 -rss_limit_mb=2048)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

case $mode in
run)
    name=${1:?fuzz/run.sh run BUILD NAME}
    bin=$build/fuzz/fuzz_$name
    out=${FUZZ_OUT:-$build/out}/$name
    seconds=${FUZZ_SECONDS:-60}
    mkdir -p "$out/corpus" "$out/findings"
    log=$out/fuzz.log
    echo "fuzz $name: ${seconds}s, new inputs in $out/corpus, log $log"
    dict=()
    [[ -f fuzz/$name.dict ]] && dict=(-dict="fuzz/$name.dict")
    rc=0
    "$bin" "${common[@]}" "${dict[@]}" -max_len="$(max_len "$name")" -max_total_time="$seconds" \
        -artifact_prefix="$out/findings/" -print_final_stats=1 \
        "$out/corpus" "fuzz/corpus/$name" >"$log" 2>&1 || rc=$?
    grep -E '^stat::number_of_executed_units|^Done ' "$log" | sed "s/^/fuzz $name: /" || true
    if [[ $rc -ne 0 ]]; then
        echo "fuzz $name: FAILED (exit $rc):" >&2
        grep -E 'ERROR: |SUMMARY: |runtime error|Test unit written to' "$log" | head -20 >&2 || true
        found=$(grep -o 'Test unit written to .*' "$log" | sed 's/Test unit written to //' | tail -1)
        echo "fuzz $name: reproducer ${found:-(none written; see $log)}" >&2
        echo "fuzz $name: replay with $bin ${found:-FILE}; then fix it and add the file to fuzz/regressions/$name/" >&2
        exit 1
    fi
    ;;
regress)
    fail=0
    for name in "$@"; do
        bin=$build/fuzz/fuzz_$name
        files=()
        for d in "fuzz/regressions/$name" "fuzz/corpus/$name"; do
            [[ -d $d ]] || continue
            while IFS= read -r -d '' f; do files+=("$f"); done < <(find "$d" -type f ! -name 'README*' -print0 | sort -z)
        done
        if [[ ${#files[@]} -eq 0 ]]; then
            echo "fuzz-regress $name: no inputs"
            continue
        fi
        log=$(mktemp "${TMPDIR:-/tmp}/icgrid-fuzz-regress.XXXXXX")
        if "$bin" "${common[@]}" "${files[@]}" >"$log" 2>&1; then
            echo "fuzz-regress $name: ${#files[@]} inputs ok"
        else
            echo "FAIL fuzz-regress $name:" >&2
            grep -E 'Running: |ERROR: |SUMMARY: |runtime error' "$log" | tail -20 >&2 || true
            fail=1
        fi
        rm -f "$log"
    done
    exit $fail
    ;;
*)
    echo "fuzz/run.sh: unknown mode $mode (run or regress)" >&2
    exit 2
    ;;
esac
