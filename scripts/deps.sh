#!/usr/bin/env bash
# Installs what icgrid needs on Debian (DESIGN.md "Dependencies") when any of
# it is missing. Idempotent, and silent when everything is already there.
#   scripts/deps.sh          build and run: compilers and libraries
#   scripts/deps.sh --test   also what the tests use: Radiance 6.0 (pyradiance),
#                            valgrind, Slurm and MUNGE (scripts/grid/slurm-local.sh
#                            starts a one-node cluster of them for the tests), and
#                            clang with libFuzzer for `make fuzz` and the replay of
#                            fuzz/regressions/ in `make test` (bookworm's clang 14:
#                            its sanitizer and libFuzzer runtimes are the package
#                            libclang-rt-14-dev, only a recommendation of clang)
set -euo pipefail

packages=(
    build-essential pkg-config
    libembree-dev libopenexr-dev libcglm-dev libflann-dev libassimp-dev
    libcmocka-dev libpng-dev libstb-dev
    parallel gnuplot-nox ffmpeg
)

as_root() {
    if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

install_debian() {
    local missing=() p
    for p in "$@"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$' || missing+=("$p")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    echo "deps.sh: installing ${missing[*]}" >&2
    export DEBIAN_FRONTEND=noninteractive
    as_root apt-get update -qq
    as_root apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

# Radiance's binaries come with the PyPI package pyradiance; Debian's own
# Python refuses pip installs into the system, hence the fallbacks.
install_pyradiance() {
    python3 -c 'import pyradiance' 2>/dev/null && return 0
    echo "deps.sh: installing pyradiance (Radiance 6.0) from PyPI" >&2
    python3 -m pip --version >/dev/null 2>&1 || install_debian python3-pip
    python3 -m pip install --quiet pyradiance 2>/dev/null ||
        python3 -m pip install --quiet --user pyradiance 2>/dev/null ||
        python3 -m pip install --quiet --break-system-packages pyradiance
    python3 -c 'import pyradiance'
}

main() {
    install_debian "${packages[@]}"
    if [ "${1:-}" = "--test" ]; then
        install_debian valgrind slurm-wlm munge clang libclang-rt-14-dev
        install_pyradiance
    fi
}

main "$@"
