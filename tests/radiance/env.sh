# Sourced by the scripts that run Radiance 6.0: puts the binaries of the
# PyPI package pyradiance (rpict, oconv, pvalue, ...) on PATH and its lib/
# on RAYPATH. `radiance_env` returns 1, with a message, when it is missing.
radiance_env() {
    local pkg
    pkg=$(python3 -c 'import os, pyradiance; print(os.path.dirname(pyradiance.__file__))' 2>/dev/null) || {
        echo "pyradiance is not installed (./scripts/deps.sh --test installs it)" >&2
        return 1
    }
    export PATH="$pkg/bin:$PATH" RAYPATH=".:$pkg/lib"
}

# The opening of a test against Radiance, for the test named $1:
# radiance_or_skip puts Radiance on PATH or says the test is skipped and
# exits 0; radiance_tool prints the absolute path of build/tools/$2 (or
# $TOOLS/$2), or says it is not built and fails (call it as
# `x=$(radiance_tool NAME TOOL) || exit 2`); radiance_workdir makes a
# temporary folder ($tmp), removed at exit unless KEEP is set, and enters it.
radiance_or_skip() {
    radiance_env 2>/dev/null && return 0
    echo "$1: skipped, pyradiance is not installed"
    exit 0
}
radiance_tool() {
    local t=${TOOLS:-build/tools}/$2
    [[ -x $t ]] || { echo "$1: $t is not built (make build/tools/$2)" >&2; return 2; }
    echo "$(cd "$(dirname "$t")" && pwd)/$2"
}
radiance_workdir() {
    tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-$1.XXXXXX")
    if [[ -n ${KEEP:-} ]]; then echo "keeping $tmp"; else trap 'rm -rf "$tmp"' EXIT; fi
    cd "$tmp"
}
