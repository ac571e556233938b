# bench/lib.sh: what the benchmark scripts share; sourced, not run.
# shellcheck shell=bash

# bench_now: the wall clock in seconds, to the microsecond
bench_now() { printf '%s' "${EPOCHREALTIME/,/.}"; }

# bench_out DIR: makes DIR and prints its absolute path (the scripts enter
# the scenes' folders, for oconv)
bench_out() {
    mkdir -p "$1"
    (cd "$1" && pwd)
}

# bench_render_seconds JSON: the "render" time of an icgrid --stats file
bench_render_seconds() {
    awk -F'[:,]' '/"render":/ {for (i = 1; i <= NF; i++) if ($i ~ /"render"/) print $(i + 1) + 0}' "$1"
}

# bench_raw_error A B: the relative RMSE of luminance of A against B, as
# $imgcmp (tests/tools/imgcmp) gives it with --clamp 1: over B's mean
# luminance, visible lights and their neighbours left out
bench_raw_error() { "${imgcmp:?}" --clamp 1 "$1" "$2" | awk '{print $8}'; }

# bench_error A B NOISE: the same, with NOISE (the error between two
# renders of a reference with different seeds) taken out: sqrt(e^2 -
# NOISE^2 / 2), the error against the truth when the reference is one of the
# two and independent of A
bench_error() {
    "${imgcmp:?}" --clamp 1 "$1" "$2" |
        awk -v n="$3" '{ e = $8 * $8 - n * n / 2; printf "%.4f\n", (e > 0 ? sqrt(e) : 0) }'
}
