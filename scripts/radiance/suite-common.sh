# scripts/radiance/suite-common.sh: small helpers the phases of
# scripts/radiance-suite.sh share: the lists of a plan, a table cell cut
# from a log, times, and the 5% rule. Sourced by scripts/radiance-suite.sh.
# shellcheck shell=bash

# NUL-separated list file -> the array named $2
# shellcheck disable=SC2034  # into is the caller's array
read_list() {
    local -n into=$2
    into=()
    [[ -s $1 ]] && mapfile -d '' -t into <"$1"
    return 0
}

# the last line of a log, cut for a table cell; $2 if the log is empty
last_line() {
    local line
    line=$(grep -v '^[[:space:]]*$' "$1" | tail -n 1 || true)
    cell "${line:-${2:-failed}}"
}

# the first error line of icgrid, shortened: "FILE:LINE: what: why" keeps
# FILE:LINE: what
first_error() {
    local line
    line=$(grep -m1 -v '^[[:space:]]*$' "$1" || true)
    line=${line#icgrid render: }
    line=${line#./}
    if [[ $line =~ ^([^:\ ]+:[0-9]+:\ [^:]+):\  ]]; then
        line=${BASH_REMATCH[1]}
    fi
    cell "${line:-${2:-failed}}"
}

# rpict's (or mkillum's) error in its log: the first fatal or error line,
# else the last line; $2 if the log is empty
tool_error() {
    local line
    line=$(grep -m1 -iE 'fatal|error|cannot' "$1" || true)
    [[ -n $line ]] || line=$(grep -v '^[[:space:]]*$' "$1" | tail -n 1 || true)
    cell "${line:-$2}"
}

# a table cell: | escaped, cut to 120 characters
cell() {
    local s=${1//|/\\|}
    ((${#s} > 120)) && s="${s:0:117}..."
    printf '%s' "$s"
}

# the time now, and the seconds from one such time to another
now() { date +%s.%N; }
seconds() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }

# the ratio of the means is within 5% of 1
within() { awk -v r="$1" 'BEGIN { exit !(r >= 0.95 && r <= 1.05) }'; }
