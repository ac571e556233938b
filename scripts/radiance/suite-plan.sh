# scripts/radiance/suite-plan.sh: the cases scripts/radiance-suite.sh runs
# and the plan of each rif they need, made by scripts/radiance/rif.py in
# $work/plan/RIF/ (the files oconv and icgrid load, the views, each view's
# rpict and icgrid arguments; rif.py's header lists them). Sourced by
# scripts/radiance-suite.sh.
# shellcheck shell=bash disable=SC2154  # the settings of suite-options.sh

# the cases "rif view" to run: --only, else --quick's expected ones, else all
wanted() {
    if ((${#only[@]})); then
        printf '%s\n' "${only[@]}"
    elif ((quick)); then
        expected_cases
    else
        local rif v
        for rif in "$work"/suite/*.rif; do
            rif=$(basename "$rif" .rif)
            while read -r v; do echo "$rif $v"; done <"$work/plan/$rif/views"
        done
    fi
}

# the "rif view" lines of --expected, without comments and other lines
expected_cases() {
    sed 's/#.*//' "$expected" | awk 'NF == 2 { print $1, $2 }'
}

# the plan of every rif a case needs (of every rif when all run); a rif that
# rif.py cannot plan gets an error file, the note of its cases
plan_rifs() {
    local rif rifs
    mkdir -p "$work/plan"
    if ((${#only[@]} || quick)); then
        rifs=$(wanted | awk '{ print $1 }' | sort -u)
    else
        rifs=$(for rif in "$work"/suite/*.rif; do basename "$rif" .rif; done)
    fi
    for rif in $rifs; do
        [[ -f $work/suite/$rif.rif ]] || continue
        (cd "$work/suite" && python3 "$root/scripts/radiance/rif.py" . "$rif.rif" "$work/plan" "$size" "$ad" "$spp") ||
            echo "rif.py failed on $rif.rif" >"$work/plan/$rif/error"
    done
}
