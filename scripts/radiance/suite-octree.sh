# scripts/radiance/suite-octree.sh: the octree rpict renders for each rif of
# scripts/radiance-suite.sh, built as rad builds it: oconv of the plan's
# files, and for illum files rad's mkillum step (src/util/rad.c, oconv()),
# whose output icgrid loads too. Sourced by scripts/radiance-suite.sh.
# shellcheck shell=bash disable=SC2154  # the settings of suite-options.sh

# the octree of one rif, as rad builds it (with mkillum's output for illum
# files); once a rif. Prints nothing; leaves $work/oct/RIF.oct or RIF.err
build_octree() {
    local rif=$1 plan=$work/plan/$1 oct=$work/oct/$1.oct err=$work/oct/$1.err
    [[ -e $oct || -e $err ]] && return 0
    mkdir -p "$work/oct"
    local -a oconv_args illum
    read_list "$plan/oconv" oconv_args
    read_list "$plan/illum" illum
    if ! (cd "$work/suite" && oconv "${oconv_args[@]}") >"$oct.0" 2>"$err.log"; then
        tool_error "$err.log" "oconv failed" >"$err"
        return 0
    fi
    if ((${#illum[@]})); then
        run_mkillum "$rif" "$oct" "$err" "${oconv_args[@]}" || return 0
    else
        mv "$oct.0" "$oct"
    fi
}

# rad's mkillum step: OCT.0 and the illum files -> mkillum -> RIF-mkillum.rad,
# OCT = OCT.0 and that; 1 (and ERR says why) if a step fails
run_mkillum() {
    local rif=$1 oct=$2 err=$3 status=0 i
    shift 3
    local -a illum mkillum_opts flags=()
    read_list "$work/plan/$rif/illum" illum
    read_list "$work/plan/$rif/mkillum" mkillum_opts
    for i in "$@"; do [[ $i == -* ]] && flags+=("$i"); done
    echo "radiance-suite: $rif: mkillum ${mkillum_opts[*]} < ${illum[*]}" >&2
    if ! (cd "$work/suite" && oconv "${flags[@]}" -i "$oct.0" "${illum[@]}") >"$oct.i" 2>"$err.log"; then
        tool_error "$err.log" "oconv -i failed" >"$err"
        return 1
    fi
    (cd "$work/suite" && cat "${illum[@]}" | timeout "$limit" mkillum "${mkillum_opts[@]}" "$oct.i" \
        >"$rif-mkillum.rad") 2>"$err.log" || status=$?
    if ((status == 124)); then
        echo "mkillum: timed out after $limit s" >"$err"
        return 1
    elif ((status)); then
        tool_error "$err.log" "mkillum failed" >"$err"
        return 1
    fi
    if ! (cd "$work/suite" && oconv "${flags[@]}" -f -i "$oct.0" "$rif-mkillum.rad") >"$oct" 2>"$err.log"; then
        rm -f "$oct"
        tool_error "$err.log" "oconv -f -i failed" >"$err"
        return 1
    fi
}
