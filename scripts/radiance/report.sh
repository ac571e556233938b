# scripts/radiance/report.sh: sourced by scripts/compare.sh for --radiance.
# radiance_report prints DIR/report.md of the four-way comparison: the table
# (icgrid single pass | icgrid two passes | Radiance independent | Radiance
# shared), then what each column is and the commands that made it, the
# reference and its check against rpict, the options, and the BFM plot.
# It reads what scripts/radiance/fourway.sh left (read_run, radiance_walks,
# radiance_references) and the runs' own summary.txt, config and job lists.
# shellcheck shell=bash disable=SC2154  # the variables of compare.sh and fourway.sh

columns=(singlepass twopass radiance_independent radiance_shared)

# One figure of a series in DIR/bfm.txt: series_field SERIES LABEL FIELD.
series_field() {
    awk -v head="series $1:" -v label="$2" -v field="$3" '
        index($0, head) == 1 { on = 1; next }
        /^series / { on = 0 }
        on {
            line = $0; sub(/^[ \t]+/, "", line)
            if (index(line, label " ") == 1) for (i = 1; i < NF; i++) if ($i == field) { print $(i + 1); exit }
        }' "$out/bfm.txt"
}

fmt() { # a number with 3 significant digits, "–" for none
    awk -v x="$1" 'BEGIN { if (x == "") print "–"; else printf "%.3g", x }'
}

row() { # LABEL VALUE...: one table row
    local label=$1
    shift
    printf '| %s |' "$label"
    printf ' %s |' "$@"
    echo
}

# The first job line a pipeline phase ran (logs/PHASE.jobs), without its redirections.
job_line() {
    local f=$out/$1/logs/$2.jobs
    if [[ -s $f ]]; then
        sed -n '1{s/ >.*$//;p}' "$f"
    else
        echo "(no $1/logs/$2.jobs)"
    fi
}

# The options each renderer took its default of (not given), "OPT icgrid's rpict's".
defaults_note() {
    local o given=" ${amb_args[*]} ${rad_args[*]} $rpict_opts " parts=()
    for o in -aa -ar -ad -as -lr; do
        [[ $given == *" $o "* ]] && continue
        parts+=("\`$o\` $(icgrid_default "$o") and $(rpict -defaults | awk -v o="$o" '$1 == o { printf "%g", $2; exit }')")
    done
    local IFS=';'
    printf '%s' "${parts[*]}" | sed 's/;/; /g'
}

radiance_report() {
    local s k label size
    size=$(sed -n 's/^series singlepass: .*), \([0-9]*x[0-9]*\),.*/\1/p' "$out/bfm.txt")
    echo "# icgrid against Radiance's animation modes"
    echo
    echo "Written by scripts/compare.sh on $(date '+%Y-%m-%d %H:%M:%S'): the walk-through"
    echo "\`$view_path\` ($nframes frames, \`-x $width -y $height\`, frames $size) of \`${scenes[*]}\`,"
    echo "rendered four ways on this machine ($(nproc) cores), one after the other, by"
    echo "\`scripts/compare.sh --radiance\` run in \`$PWD\`."
    echo
    row "" "icgrid single pass" "icgrid two passes" "Radiance independent" "Radiance shared"
    echo "|---|---:|---:|---:|---:|"
    local -a cells=()
    for s in "${columns[@]}"; do cells+=("$(frames_makespan "$s")"); done
    row "makespan to the frames (s)" "${cells[@]}"
    cells=()
    for s in "${columns[@]}"; do cells+=("$(ratio "$(frames_makespan radiance_shared)" "$(frames_makespan "$s")")"); done
    row "speed-up over Radiance shared" "${cells[@]}"
    cells=()
    for s in "${columns[@]}"; do cells+=("$(makespan "$s")"); done
    row "makespan with the evaluation (s)" "${cells[@]}"
    cells=()
    for s in "${columns[@]}"; do cells+=("$(get "$s" job_seconds)"); done
    row "sum of job times (s)" "${cells[@]}"
    row "jobs at once × threads a job" "$jobs × $threads" "$jobs × $threads" "$jobs × 1" "1 × 1"
    for label in "BFM mean" "BFM p95" "flicker index mean" "flicker index p95"; do
        cells=()
        for s in "${columns[@]}"; do cells+=("$(fmt "$(series_field "$s" "${label% *}" "${label##* }")")"); done
        row "$label" "${cells[@]}"
    done
    if ((!no_reference)); then
        for k in "${refs[@]}"; do
            cells=()
            for s in "${columns[@]}"; do cells+=("$(fmt "${rmse[$s,$k]}")"); done
            row "relative RMSE, frame $k" "${cells[@]}"
        done
        cells=()
        for s in "${columns[@]}"; do
            cells+=("**$(for k in "${refs[@]}"; do echo "${rmse[$s,$k]}"; done | awk '{ t += $1; n++ } END { printf "%.3g", t / n }')**")
        done
        row "relative RMSE, mean of ${#refs[@]}" "${cells[@]}"
    fi
    echo
    echo "Makespan to the frames: the wall clock from the start of the run to its last frame (for icgrid"
    echo "every phase before the evaluation, for Radiance oconv and every frame), from the last run of each"
    echo "that did every job; the speed-up is Radiance shared's over each column's. With the evaluation: for"
    echo "icgrid also its BFM, plots and video (Radiance's columns make none: the same figure)."
    echo "~ marks a mode whose runs were all resumed, its makespan estimated as its job times over its job slots."
    echo "Job times: the sum of every job's own time. BFM and the flicker index:"
    echo "\`icgrid bfm\` over the frames${region[*]:+ (\`${region[*]}\`)}, the same tiles for all (docs/METRICS.md)."
    ((no_reference)) || echo "Relative RMSE: \`icgrid diff --clamp $diff_clamp FRAME REFERENCE\`, the RMSE of luminance over the reference's mean, luminance clamped at $diff_clamp (what a display shows; a small overexposed window's aliased edge would otherwise be all of the error)."
    echo
    echo "## The columns"
    echo
    echo "**icgrid single pass** (\`singlepass/\`, its \`report.md\`): every frame one \`icgrid render\`"
    echo "job with its own empty irradiance cache, on $jobs job slots (GNU parallel). Made by"
    echo "\`scripts/grid/pipeline --mode singlepass --out $out/singlepass ${args[*]}\`; frame 0's job:"
    echo
    echo "    $(job_line singlepass pass2)"
    echo
    echo "**icgrid two passes** (\`twopass/\`): $(grep -c . "$out/twopass/keyframes.txt") keyframes"
    echo "(\`icgrid keyframes\`), one \`icgrid prepass\` job each filling a cache shard, one"
    echo "\`icgrid merge\`, then every frame one \`icgrid render\` job reading the merged cache."
    echo "Made by \`scripts/grid/pipeline --mode twopass --out $out/twopass ${args[*]}\`; the first"
    echo "keyframe's, the merge's and frame 0's jobs:"
    echo
    echo "    $(job_line twopass pass1)"
    echo "    $(job_line twopass merge)"
    echo "    $(job_line twopass pass2)"
    for s in independent shared; do
        echo
        if [[ $s == independent ]]; then
            echo "**Radiance independent** (\`radiance_independent/\`): every frame its own \`rpict\` job"
            echo "with a fresh ambient cache (no \`-af\`), $jobs at a time (GNU parallel; rpict is one thread)."
        else
            echo "**Radiance shared** (\`radiance_shared/\`): the frames in sequence, each reading and"
            echo "extending one ambient file, \`radiance_shared/ambient.amb\`, as \`ranimate\` does; one"
            echo "rpict at a time, since every frame needs the records of those before."
        fi
        echo "Made by \`${walk_cmd[$s]}\`:"
        echo
        echo "    $(get "radiance_$s" oconv)"
        echo "    $(get "radiance_$s" rpict | sed 's|VIEW|VIEW_LINE_K|; s|scene.oct$|scene.oct > frames/frame_KKKK.hdr|')"
        echo
        echo "where VIEW_LINE_K is line K of the camera path (frame K, counted from 0)."
    done
    echo
    echo "## Options"
    echo
    echo "Both renderers got \`-x $width -y $height\` (maxima; both shrink one side to keep pixels"
    echo "square, so the frames match pixel for pixel) and the ambient options \`${amb_args[*]:-(none)}\`."
    if ((${#rad_args[@]})); then
        echo "Radiance also got the options of the same meaning in rpict, \`${rad_args[*]}\`, and"
    else
        echo "Radiance also got"
    fi
    echo "\`-lw 0\` (every bounce counts, as in icgrid; Radiance's default weight limit drops"
    echo "deep bounces)${rpict_opts:+, and \`--rpict-opts\` \`$rpict_opts\`}."
    ((${#ignored[@]} == 0)) || echo "icgrid's own options \`${ignored[*]}\` went to icgrid only."
    local note
    note=$(defaults_note)
    [[ -z $note ]] || echo "Not given, each renderer took its own default (icgrid's, then rpict's): $note."
    echo "Every other rpict option is its default: \`$(rpict -defaults | awk '$1 ~ /^-(ps|pt|pj|ds|dj|dt|dc)$/ { printf "%s%s %g", sep, $1, $2; sep = " " }')\`"
    echo "(one light sample at each light piece's centre, pixels sampled every 4 and filled in"
    echo "where they agree), where icgrid cuts lights the camera sees into up to 16 × 16 pieces"
    echo "(\`--camera-ds\`, docs/RENDERING.md). In soft shadows that, more than the ambient cache,"
    echo "can be most of the Radiance columns' RMSE (docs/PIPELINE.md, \"Comparing with Radiance\")."
    ((no_reference)) || reference_section
    echo
    echo "## Flicker"
    echo
    echo "BFM against frame, all four series (\`bfm.png\`; per frame \`bfm.csv\`):"
    echo
    echo '![BFM of the four series](bfm.png)'
    echo
    echo "The flicker index against frame (\`flicker.png\`: each frame's mean over its tiles):"
    echo
    echo '![Flicker index of the four series](flicker.png)'
    echo
    echo '```'
    cat "$out/bfm.txt"
    echo '```'
}

reference_section() {
    local k0=${refs[0]} kk ratio
    kk=$(printf '%04d' "$((10#$k0))")
    echo
    echo "## The reference"
    echo
    echo "Frames ${refs[*]} rendered converged with icgrid into \`reference/frame_KKKK.exr\`"
    echo "(times in \`reference/*.seconds\`: $(for k in "${refs[@]}"; do cat "$out/reference/frame_$(printf '%04d' "$((10#$k))").exr.seconds"; done | awk '{ printf "%s%s s", sep, $1; sep = ", " }')):"
    echo
    echo "    $(cat "$out/reference/frame_$kk.exr.cmd")"
    echo
    echo "\`-pj 0\` puts every sample at the pixel's centre, like the frames' one sample;"
    echo "\`--spp 16\` with \`--coarse-shadows 0\` and \`--camera-ds 0.001\` converges direct light and"
    echo "its soft shadows (16 different fixed light patterns of up to 16 × 16 pieces, every"
    echo "shadow ray traced); the cache, \`-aa ${ref_amb[-aa]} -ad ${ref_amb[-ad]} -as ${ref_amb[-as]} -ar ${ref_amb[-ar]}\`, is much finer"
    echo "than the run's (by default a third of its \`-aa\`, 4 × its \`-ad\` and at least 2048, 4 × its \`-as\`,"
    echo "2 × its \`-ar\`; \`--reference-opts\` overrides), so the indirect light converges too."
    echo "A reference is rendered again only when its command changes (\`reference/*.cmd\`)."
    echo
    if ((!rpict_check)); then
        echo "No check against rpict's converged answer was run (\`--no-rpict-check\`)."
        return 0
    fi
    ratio=$(awk -v a="$check_mean_rpict" -v b="$check_mean_icgrid" 'BEGIN { if (b > 0) printf "%.3f", a / b; else print "–" }')
    echo "**Check against Radiance**: rpict's converged answer of frame $k0 (\`reference/radiance_frame_$kk.hdr\`,"
    echo "$(cat "$out/reference/radiance_frame_$kk.hdr.seconds") s), with the same fine ambient settings:"
    echo
    echo "    $(cat "$out/reference/radiance_frame_$kk.hdr.cmd") > reference/radiance_frame_$kk.hdr"
    echo
    echo "against icgrid's reference: relative RMSE **$(fmt "$check_rmse")**, mean luminance"
    echo "$(fmt "$check_mean_rpict") (rpict) and $(fmt "$check_mean_icgrid") (icgrid), ratio **$ratio**. rpict's \`-dj 1\`"
    echo "jitters the light samples at random for every pixel, so part of that difference is its noise."
}
