# scripts/radiance/suite-options.sh: the command line of
# scripts/radiance-suite.sh (its header is the usage text) and the settings
# the other phases read: out suite work size ad spp limit quick check
# expected only, and ICGRID and TOOLS. Sourced by scripts/radiance-suite.sh,
# which sets root.
# shellcheck shell=bash disable=SC2034,SC2154  # root is the driver's; the settings are read by the other phases

out=out/radiance-suite.md
suite=${RADIANCE_SUITE:-$root/../shared/radiance-tests}
work='' size='' ad='' spp='' limit=240 quick=0 check=0
expected=$root/tests/radiance/suite-expected-load.txt
only=()

usage() {
    sed -n '/^# usage:/,/^# Exits/s/^# \{0,1\}//p' "$root/scripts/radiance-suite.sh" >&2
    exit 2
}

parse_args() {
    while (($#)); do
        case $1 in
        --out | --suite | --work | --size | --ad | --spp | --timeout | --only | --expected)
            (($# >= 2)) || { echo "radiance-suite.sh: $1 needs a value" >&2; usage; }
            case $1 in
            --out) out=$2 ;;
            --suite) suite=$2 ;;
            --work) work=$2 ;;
            --size) size=$2 ;;
            --ad) ad=$2 ;;
            --spp) spp=$2 ;;
            --timeout) limit=$2 ;;
            --only) only+=("$2") ;;
            --expected) expected=$2 ;;
            esac
            shift 2 ;;
        --quick) quick=1; shift ;;
        --check) check=1; shift ;;
        -h | --help) usage ;;
        *) echo "radiance-suite.sh: unknown option $1" >&2; usage ;;
        esac
    done
    if ((quick)); then
        size=${size:-16} ad=${ad:-16} spp=${spp:-32}
    fi
    size=${size:-64} ad=${ad:-64} spp=${spp:-256}
    local n
    for n in "$size" "$ad" "$spp" "$limit"; do
        [[ $n =~ ^[1-9][0-9]*$ ]] || { echo "radiance-suite.sh: '$n' is no positive whole number" >&2; exit 2; }
    done
    [[ -d $suite ]] || { echo "radiance-suite.sh: no suite at $suite" >&2; exit 2; }
    [[ -f $expected ]] || { echo "radiance-suite.sh: no file $expected" >&2; exit 2; }
}

# ICGRID and TOOLS (the environment's, else this repository's), absolute,
# since the renders run in the copy of the suite; exit 2 without them
find_tools() {
    ICGRID=$(realpath "${ICGRID:-$root/bin/icgrid}")
    TOOLS=$(realpath "${TOOLS:-$root/build/tools}")
    [[ -x $ICGRID ]] || { echo "radiance-suite.sh: no icgrid at $ICGRID (make bin/icgrid)" >&2; exit 2; }
    [[ -x $TOOLS/imgcmp ]] || { echo "radiance-suite.sh: no $TOOLS/imgcmp (make build/tools/imgcmp)" >&2; exit 2; }
}
