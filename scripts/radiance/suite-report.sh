# scripts/radiance/suite-report.sh: the report of scripts/radiance-suite.sh
# (the Markdown table of $work/rows.tsv and its summary, to --out and
# stdout) and --check's verdict on the rows and --expected. Sourced by
# scripts/radiance-suite.sh.
# shellcheck shell=bash disable=SC2154  # the settings of suite-options.sh

# the rows of $work/rows.tsv as a Markdown table
table() {
    echo "| rif | view | icgrid loads | icgrid mean | rpict mean | ratio | rel. RMSE | icgrid s | rpict s | notes |"
    echo "|---|---|---|---|---|---|---|---|---|---|"
    local rif view loads imean rmean ratio rmse its rts note
    while IFS=$'\t' read -r rif view loads imean rmean ratio rmse its rts note; do
        echo "| $rif | $view | $loads | $imean | $rmean | $ratio | $rmse | $its | $rts | $note |"
    done <"$work/rows.tsv"
}

# the counts of the table's last line
summary() {
    awk -F'\t' '{ n++ } $3 == "yes" { y++ } $3 ~ /^missing input/ { m++ } $3 == "not run" { r++ }
        $10 == "within 5%" { w++ }
        END { printf "%d cases: icgrid loads %d (%d within 5%% of rpict), %d need a missing input file, ", n, y, w, m
              printf "%d were not run, %d do not load.\n", r, n - y - m - r }' "$work/rows.tsv"
}

# the heading, the table and the summary: $work/report.md, copied to --out and printed
report() {
    {
        echo "# Radiance's own render tests: icgrid and rpict"
        echo
        echo "Written by \`scripts/radiance-suite.sh\` on $(date '+%Y-%m-%d %H:%M'): ${size} x ${size} pixels,"
        echo "-ab 1 -aa 0; rpict -ad $ad at $((4 * size)) x $((4 * size)), box-filtered by pfilt; icgrid --spp $spp."
        echo "Mean luminance: Rec. 709 weights of the pictures' RGB (no 179)."
        echo
        table
        echo
        summary
    } >"$work/report.md"
    mkdir -p "$(dirname "$out")"
    cp "$work/report.md" "$out"
    cat "$work/report.md"
}

# --check: 1 if a loaded case is outside 5% (or has no rpict mean to compare
# with), or an expected case does not load
verdict() {
    local bad=0 rif view loads ratio
    while IFS=$'\t' read -r rif view loads _ _ ratio _; do
        [[ $loads == yes ]] || continue
        if [[ $ratio == - ]] || ! within "$ratio"; then
            echo "radiance-suite: $rif $view: icgrid's mean luminance is not within 5% of rpict's (ratio $ratio)" >&2
            bad=1
        fi
    done <"$work/rows.tsv"
    while read -r rif view; do
        if ! awk -F'\t' -v r="$rif" -v v="$view" '$1 == r && $2 == v && $3 == "yes" { f = 1 } END { exit !f }' \
            "$work/rows.tsv"; then
            echo "radiance-suite: $rif $view is in $(basename "$expected") but does not load" >&2
            bad=1
        fi
    done < <(expected_cases)
    return "$bad"
}

