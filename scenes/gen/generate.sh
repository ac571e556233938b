#!/usr/bin/env bash
# generate.sh SCENEGEN: makes the procedural scenes' geometry in
# scenes/NAME/generated/ (not in git) with the scenegen executable given by
# its absolute path (`make scenes` does this).  A scenegen run is repeated
# only when one of its files is missing or older than scenegen or than this
# script (which holds the options they were made with); scenegen writes each
# file under a temporary name and renames it, so a killed run never leaves a
# half-written mesh.  Quiet on success.
set -euo pipefail

gen=${1:-}
if [[ $gen != /* || ! -x $gen ]]; then
    echo "usage: scenes/gen/generate.sh ABSOLUTE_PATH_TO_SCENEGEN (got '${gen}')" >&2
    exit 2
fi
self=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")
cd "$(dirname "$self")/.."   # scenes/

# run DIR 'FILE...' ARGS...: scenegen ARGS -o DIR, unless every FILE of DIR
# is newer than scenegen and this script
run() {
    local dir=$1 files=$2 f
    shift 2
    for f in $files; do
        if [[ ! -f $dir/$f || $dir/$f -ot $gen || $dir/$f -ot $self ]]; then
            "$gen" "$@" -o "$dir"
            return
        fi
    done
}

temple_files="columns.ply walls.ply ceilings.ply paving.ply"
# temple.rad: about 10^6 triangles (28 columns of 37,000)
run temple/generated/full "$temple_files" temple --columns 8 --flutes 24 --facets 8 --segments 96
# temple_coarse.rad: about 10^5 triangles, for tests
run temple/generated/coarse "$temple_files" temple --columns 8 --flutes 16 --facets 4 --segments 28
# temple_tiny.rad: about 10^4 triangles, the low end of bench/triangles.sh
run temple/generated/tiny "$temple_files" temple --columns 8 --flutes 8 --facets 1 --segments 20
