# scripts/grid/phases/merge.sh: the shards merged into merged.icc, again when it is
# missing or bad, or when it or a shard is not what the last merge recorded
# (merge_record: checksums of the shards and of merged.icc).
# Sets merged_sum, the checksum frames name their cache by.
# shellcheck shell=bash

phase_merge() {
    # (c) merge: again when it is missing or bad, or it or a shard changed
    # since the last merge.
    t0=$(now)
    merged=$out/merged.icc
    merged_list=$out/stats/merge.shards
    need_merge=0
    if ! cache_ok "$merged" || [[ ! -s $out/stats/merge.json ]]; then
        need_merge=1
    elif [[ ! -f $merged_list || $(<"$merged_list") != "$(merge_record "$merged" "${shards[@]}")" ]]; then
        need_merge=1
    fi
    reset_jobs
    if ((need_merge)); then
        rm -f "$merged_list"
        cmd=""
        if ((backend_async)); then
            # it runs after every pass-1 task, whatever became of them: the
            # shards there are then, and a failed task costs its keyframe only
            qadd "$here/backends/merge-existing.sh" "$icgrid" "$merged" "$out/stats/merge.json" "$merged_list" \
                "${shards[@]}"
        else
            qadd "$icgrid" merge -o "$merged" --stats "$out/stats/merge.json" "${shards[@]}"
        fi
        cmd+=" >"
        qadd "$out/logs/merge.log"
        add_job merge "$out/logs/merge.log" "${cmd# } 2>&1"
    fi
    ran[merge]=$need_merge
    skipped[merge]=$((1 - need_merge))
    backend_run merge "merge" "$((1 - need_merge))"
    wall[merge]=$(elapsed "$t0" "$(now)")
    # Frames name the merged cache they were rendered from by its checksum, so
    # a merge that gives the same cache again leaves them valid; a merge
    # still to come (an asynchronous backend) leaves it unknown, and every
    # frame to render.
    merged_sum=""
    if ((need_merge && backend_async)); then
        return 0
    fi
    if ((need_merge)); then
        merge_record "$merged" "${shards[@]}" >"$merged_list.tmp.$$" && mv -f "$merged_list.tmp.$$" "$merged_list"
    fi
    merged_sum=$(sha256sum "$merged" | cut -d' ' -f1)
}
