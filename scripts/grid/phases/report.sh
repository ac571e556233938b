# scripts/grid/phases/report.sh: the figures of the run (makespan, job times, cache hit
# ratios, flicker), summary.txt for scripts/compare.sh, and report.md.
# shellcheck shell=bash

phase_report() {

    bfm_field() { # LINE-LABEL FIELD: e.g. "BFM" max
        awk -v label="$1" -v field="$2" '
            { line = $0; sub(/^[ \t]+/, "", line) }
            index(line, label " ") == 1 {
                for (i = 1; i < NF; i++) if ($i == field) { print $(i + 1); exit }
            }' "$out/bfm.txt"
    }

    frame_stats=("$out"/stats/frame_*.json)
    # Level-0 hit ratios of the frames: mean of the per-frame ratios, and the pooled one.
    hit_figures=$(stats_rows "${frame_stats[@]}" | awk '$2 != "-" && $3 != "-" { n++; if ($2 + $3 > 0) { r = $2 / ($2 + $3); s += r; if (n == 1 || r < lo) lo = r; if (n == 1 || r > hi) hi = r }
                 H += $2; M += $3; C += $4 }
                END { if (n) printf "%.4f %.4f %.4f %.4f %d %.0f", s / n, lo, hi, (H + M > 0 ? H / (H + M) : 0), n, C / n }')
    read -r hit_mean hit_min hit_max hit_pooled hit_n created_mean <<<"${hit_figures:-- - - - 0 -}"

    worktime[pass2]=$(stats_rows "${frame_stats[@]}" | awk '$1 != "-" { s += $1 } END { print s + 0 }')
    if [[ $mode == twopass ]]; then
        prepass_stats=()
        for k in "${keyframes[@]}"; do
            prepass_stats+=("$out/stats/prepass_$(pad "$((10#$k))").json")
        done
        worktime[pass1]=$(sum_seconds "${prepass_stats[@]}")
        worktime[merge]=$(sum_seconds "$out/stats/merge.json")
    fi
    total_work=$(awk -v a="${worktime[pass1]:-0}" -v b="${worktime[merge]:-0}" -v c="${worktime[pass2]}" \
        'BEGIN { printf "%.1f", a + b + c }')
    jobs_run=$((${ran[pass1]:-0} + ${ran[merge]:-0} + ${ran[pass2]:-0}))
    jobs_total=$((jobs_run + ${skipped[pass1]:-0} + ${skipped[merge]:-0} + ${skipped[pass2]:-0}))
    # The makespan of the last run that did every job (a run from scratch) is kept:
    # a rerun that finishes an interrupted run, or finds nothing to do, says so.
    if ((jobs_run == jobs_total)); then
        if [[ $mode == twopass ]]; then
            phases="keyframes ${wall[keyframes]} s, pass 1 ${wall[pass1]} s, merge ${wall[merge]} s, pass 2 ${wall[pass2]} s"
        else
            phases="frames ${wall[pass2]} s"
        fi
        # frames: up to the last frame, without the evaluation (the BFM, its plots, the video)
        printf 'makespan=%s\nframes=%s\nphases=%s, evaluate %s s\nwhen=%s\n' "$run_seconds" \
            "$(awk -v a="$run_seconds" -v b="${wall[evaluate]:-0}" 'BEGIN { printf "%.1f", a - b }')" "$phases" \
            "${wall[evaluate]}" "$(date '+%Y-%m-%d %H:%M:%S')" >"$out/stats/timing.txt"
    fi
    full_makespan=$(sed -n 's/^makespan=//p' "$out/stats/timing.txt" 2>/dev/null || true)
    full_frames=$(sed -n 's/^frames=//p' "$out/stats/timing.txt" 2>/dev/null || true)
    full_phases=$(sed -n 's/^phases=//p' "$out/stats/timing.txt" 2>/dev/null || true)
    full_when=$(sed -n 's/^when=//p' "$out/stats/timing.txt" 2>/dev/null || true)

    bfm_mean=$(bfm_field BFM mean)
    bfm_max=$(bfm_field BFM max)
    bfm_p95=$(bfm_field BFM p95)
    fi_mean=$(bfm_field "flicker index" mean)
    fi_p95=$(bfm_field "flicker index" p95)
    tile_mean=$(bfm_field "tile BFM" mean)
    brightness=$(bfm_field brightness mean)

    merge_line=""
    merged_records=""
    if [[ $mode == twopass ]]; then
        merge_line=$(grep -m1 '^records:' "$out/logs/merge.log" 2>/dev/null || true)
        merged_records=$("$icgrid" cache verify "$out/merged.icc" 2>/dev/null | awk '{ for (i = 1; i < NF; i++) if ($(i + 1) ~ /^records/) print $i }')
    fi

    # A machine-readable summary (scripts/compare.sh reads it).
    {
        echo "mode=$mode"
        echo "frames=$nframes"
        echo "makespan=$run_seconds"
        echo "makespan_full=${full_makespan}"
        echo "makespan_frames_full=${full_frames}"
        echo "jobs_run=$jobs_run"
        echo "jobs_total=$jobs_total"
        echo "job_seconds=$total_work"
        echo "bfm_mean=$bfm_mean"
        echo "bfm_max=$bfm_max"
        echo "bfm_p95=$bfm_p95"
        echo "flicker_mean=$fi_mean"
        echo "flicker_p95=$fi_p95"
        echo "hit_ratio_mean=$hit_mean"
        echo "hit_ratio_pooled=$hit_pooled"
        echo "merged_records=$merged_records"
    } >"$out/summary.txt.tmp.$$"
    mv -f "$out/summary.txt.tmp.$$" "$out/summary.txt"

    # ---- report.md ---------------------------------------------------------------

    rel() {
        printf '%s' "${1#"$out"/}"
    }

    {
        echo "# icgrid pipeline: $mode"
        echo
        echo "Run of $(date '+%Y-%m-%d %H:%M:%S'), written by scripts/grid/pipeline into \`$out\`."
        echo
        echo "## Configuration"
        echo
        echo "| setting | value |"
        echo "|---|---|"
        echo "| mode | $mode ($backend backend) |"
        echo "| camera path | \`$view_path\`, $nframes frames |"
        echo "| scene | $(printf '\x60%s\x60 ' "${scenes[@]}")|"
        size=$(jnum "${frame_stats[0]}" width)x$(jnum "${frame_stats[0]}" height)
        echo "| image | -x $width -y $height (frames $size) |"
        echo "| rendering options | \`${options[*]:-(defaults)}\` |"
        if [[ $mode == twopass ]]; then
            echo "| keyframes | ${#keyframes[@]}: ${keyframes[*]} |"
            echo "| pass-1 stop rule | level-0 hits ≥ $stop_ratio × misses after $base_rays primary rays |"
        fi
        echo "| job slots | $jobs × $threads thread(s) ($cores cores) |"
        echo "| icgrid | \`$icgrid_source\` (run as its copy \`bin/icgrid\`) |"
        echo
        echo "Repeat (or finish) the run: \`scripts/grid/pipeline --config $out/config\`."
        echo
        echo "## Time"
        echo
        if ((jobs_run == jobs_total)); then
            echo "Makespan: **$run_seconds s** (wall clock of the whole run, every job run);"
            echo "$full_frames s to the last frame, before the evaluation."
        else
            echo "This run: $run_seconds s, $jobs_run of $jobs_total jobs run (the others were done and valid)."
            if [[ -n $full_makespan ]]; then
                echo "The last run that did every job ($full_when): makespan **$full_makespan s**;"
                echo "$full_phases."
            fi
        fi
        echo
        echo "| phase | jobs run | already done | wall clock (s) | sum of job times (s) |"
        echo "|---|---:|---:|---:|---:|"
        if [[ $mode == twopass ]]; then
            echo "| keyframes | ${ran[keyframes]} | ${skipped[keyframes]} | ${wall[keyframes]} | – |"
            echo "| pass 1 | ${ran[pass1]} | ${skipped[pass1]} | ${wall[pass1]} | $(printf '%.1f' "${worktime[pass1]}") |"
            echo "| merge | ${ran[merge]} | ${skipped[merge]} | ${wall[merge]} | $(printf '%.1f' "${worktime[merge]}") |"
            echo "| pass 2 | ${ran[pass2]} | ${skipped[pass2]} | ${wall[pass2]} | $(printf '%.1f' "${worktime[pass2]}") |"
        else
            echo "| frames | ${ran[pass2]} | ${skipped[pass2]} | ${wall[pass2]} | $(printf '%.1f' "${worktime[pass2]}") |"
        fi
        echo "| evaluate | – | – | ${wall[evaluate]} | – |"
        echo "| **whole run** | $jobs_run | $((jobs_total - jobs_run)) | $run_seconds | $total_work |"
        echo
        echo "Wall clock is this run's; job times are the \"seconds\" \"total\" of every"
        echo "output's statistics (\`stats/*.json\`), also of jobs done by an earlier run."
        echo
        echo "## Irradiance cache"
        echo
        if [[ $mode == twopass ]]; then
            echo "| shard | keyframe | pixels traced | of | level-0 hits | misses | ratio | records | seconds | stopped |"
            echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"
            # the prepass's own figures follow "pixels_traced" (the cache's levels come before)
            top='"pixels_traced"'
            for i in "${!keyframes[@]}"; do
                k=$((10#${keyframes[i]}))
                f=${prepass_stats[i]}
                printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "shard_$(pad "$k").icc" "$k" \
                    "$(jnum "$f" pixels_traced)" "$(jnum "$f" pixels)" "$(jnum "$f" hits "$top")" \
                    "$(jnum "$f" misses "$top")" "$(jnum "$f" ratio "$top")" "$(jnum "$f" records "$top")" "$(job_seconds "$f")" \
                    "$(sed -n 's/.*"stopped"[[:space:]]*:[[:space:]]*"\([^"]*\)".*/\1/p' "$f" 2>/dev/null)"
            done
            echo
            echo "Merge: ${merge_line:-(no records line in logs/merge.log)}; \`merged.icc\` holds ${merged_records:-?} records."
        # a Slurm run merges the shards there are (backends/merge-existing.sh)
        if grep -q 'left out' "$out/logs/merge.log" 2>/dev/null; then
            echo
            grep '^merge: ' "$out/logs/merge.log" | sed 's/^/- /'
        fi
            echo
            echo "Pass 2 (every frame from \`merged.icc\`; new records stay in the job):"
        else
            echo "Every frame with its own empty cache:"
        fi
        echo "level-0 hit ratio mean **$hit_mean** over $hit_n frames (min $hit_min, max $hit_max;"
        echo "all lookups pooled $hit_pooled); records created per frame: $created_mean on average."
        echo
        echo "## Flicker"
        echo
        echo "| measure | mean | max | p95 |"
        echo "|---|---:|---:|---:|"
        echo "| BFM | $bfm_mean | $bfm_max | $bfm_p95 |"
        echo "| tile BFM | $tile_mean | $(bfm_field "tile BFM" max) | $(bfm_field "tile BFM" p95) |"
        echo "| flicker index | $fi_mean | $(bfm_field "flicker index" max) | $fi_p95 |"
        echo
        echo "Mean brightness $brightness. \`icgrid bfm\` said (\`bfm.txt\`):"
        echo
        echo '```'
        cat "$out/bfm.txt"
        echo '```'
        echo
        echo "## Files"
        echo
        echo "- frames: \`frames/frame_NNNN.exr\`, previews \`png/frame_NNNN.png\`"
        [[ -s $out/walk.mp4 ]] && echo "- video: \`walk.mp4\` (24 frames/s)"
        [[ -n $video_note ]] && echo "- $video_note"
        echo "- BFM per frame: \`bfm.csv\`, plot \`bfm.png\`, tile heat map \`bfm_tiles.png\`"
        if [[ $mode == twopass ]]; then
            echo "- keyframes \`keyframes.txt\`, cache shards \`pass1/\`, merged cache \`merged.icc\`"
        fi
        echo "- per-job statistics \`stats/\`, logs \`logs/\` (the job lines GNU parallel ran: \`logs/*.jobs\`)"
        echo
        echo '![BFM against frame](bfm.png)'
    } >"$out/report.md.tmp.$$"
    mv -f "$out/report.md.tmp.$$" "$out/report.md"

    echo "pipeline: done in $run_seconds s ($jobs_run of $jobs_total jobs run)." \
        "frames: ${out#"$PWD"/}/frames/, video: ${out#"$PWD"/}/walk.mp4, report: ${out#"$PWD"/}/report.md"
}
