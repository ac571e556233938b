# scripts/radiance/suite-case.sh: one case (rif, view) of
# scripts/radiance-suite.sh, rendered by rpict and by icgrid in
# $work/cases/RIF-VIEW/, and its row of $work/rows.tsv. rpict renders at
# 4 x SIZE and pfilt box-filters it to SIZE, as tests/radiance/compare.sh
# does; imgcmp compares icgrid's picture with that. Sourced by
# scripts/radiance-suite.sh.
# shellcheck shell=bash disable=SC2154  # the settings of suite-options.sh

# one (rif, view): appends a tab-separated row to $work/rows.tsv:
# rif view loads icgrid_mean rpict_mean ratio rmse icgrid_s rpict_s note
# (every field but the note is non-empty: read with IFS=tab joins empty ones)
run_case() {
    local rif=$1 view=$2 plan=$work/plan/$1 dir=$work/cases/$1-$2
    mkdir -p "$dir"
    local loads=- imean=- rmean=- ratio=- rmse=- its=- rts=- note=
    if [[ ! -f $work/suite/$rif.rif ]]; then
        loads="not run" note="no $rif.rif in the suite"
    elif [[ -s $plan/missing ]]; then
        loads="missing input: $(tr '\n' ' ' <"$plan/missing" | sed 's/ $//')"
    elif ! grep -qx -- "$view" "$plan/views"; then
        loads="not run" note="$rif.rif has no view $view"
    elif [[ -s $plan/error ]]; then
        loads="not run" note=$(last_line "$plan/error")
    else
        build_octree "$rif"
        if [[ -e $work/oct/$rif.err ]]; then
            loads="not run" note=$(cell "$(cat "$work/oct/$rif.err")")
        else
            render_rpict "$rif" "$view" "$dir"
            render_icgrid "$rif" "$view" "$dir"
        fi
    fi
    printf '%s\t' "$rif" "$view" "$loads" "$imean" "$rmean" "$ratio" "$rmse" "$its" "$rts" >>"$work/rows.tsv"
    printf '%s\n' "${note:-}" >>"$work/rows.tsv"
}

# sets rmean, rts, note (run_case's locals)
render_rpict() {
    local rif=$1 view=$2 dir=$3 t0 status=0
    local -a args
    read_list "$work/plan/$rif/$view.rpict" args
    echo "radiance-suite: $rif $view: rpict" >&2
    t0=$(now)
    (cd "$work/suite" && timeout "$limit" rpict "${args[@]}" "$work/oct/$rif.oct") >"$dir/rpict.unf" \
        2>"$dir/rpict.log" || status=$?
    rts=$(seconds "$t0" "$(now)")
    ((status)) || pfilt -1 -pa 0 -x "$size" -y "$size" "$dir/rpict.unf" >"$dir/rpict.hdr" 2>"$dir/pfilt.log" || status=$?
    rm -f "$dir/rpict.unf"
    if ((status == 124)); then
        note="rpict: timed out after $limit s"
        rm -f "$dir/rpict.hdr"
        return 0
    elif ((status)); then
        note=$(tool_error "$dir/rpict.log" "rpict failed")
        rm -f "$dir/rpict.hdr"
        return 0
    fi
    if ! rmean=$(mean_luminance "$dir/rpict.hdr") || ! pvalue -h -H -df -o "$dir/rpict.hdr" >"$dir/rpict.raw"; then
        rmean=- note="rpict: no picture"
        rm -f "$dir/rpict.raw"
    fi
}

# mean luminance (Rec. 709 weights, as imgcmp) of a Radiance picture
mean_luminance() {
    pvalue -h -H -d -o "$1" | awk '{ s += 0.2126 * $1 + 0.7152 * $2 + 0.0722 * $3; n++ }
        END { if (n) printf "%.6g", s / n; else exit 1 }'
}

# sets loads, imean, ratio, rmse, its, note (run_case's locals)
render_icgrid() {
    local rif=$1 view=$2 dir=$3 t0 status=0
    local -a args files
    read_list "$work/plan/$rif/$view.icgrid" args
    read_list "$work/plan/$rif/icgrid" files
    echo "radiance-suite: $rif $view: icgrid" >&2
    t0=$(now)
    (cd "$work/suite" && timeout "$limit" "$ICGRID" render "${args[@]}" -q -o "$dir/icgrid.exr" "${files[@]}") \
        >"$dir/icgrid.log" 2>&1 || status=$?
    its=$(seconds "$t0" "$(now)")
    if ((status == 124)); then
        loads="no: timed out after $limit s"
        return 0
    elif ((status)); then
        loads="no: $(first_error "$dir/icgrid.log")"
        return 0
    fi
    loads=yes
    [[ -s $dir/rpict.raw ]] || return 0
    local cmp
    if ! cmp=$("$TOOLS/imgcmp" "$dir/icgrid.exr" "$dir/rpict.raw" 2>&1); then
        note="imgcmp: $(cell "$cmp")"
        return 0
    fi
    imean=$(field icgrid_mean "$cmp")
    ratio=$(field ratio "$cmp")
    rmse=$(field rel_rmse "$cmp")
    imean=${imean:--} ratio=${ratio:--} rmse=${rmse:--}
    within "$ratio" && note="within 5%" || note="OUTSIDE 5%"
}

# the number after NAME in imgcmp's output: field NAME OUTPUT
field() { awk -v f="$1" '{ for (i = 1; i < NF; i++) if ($i == f) print $(i + 1) }' <<<"$2"; }
