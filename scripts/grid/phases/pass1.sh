# scripts/grid/phases/pass1.sh: pass 1, one prepass job a keyframe, each writing a
# cache shard (pass1/shard_NNNN.icc); a shard that verifies and was made for
# the scene as it is now is not redone.
# Sets shards[].
# shellcheck shell=bash

phase_pass1() {
    # (b) pass 1: one prepass job a keyframe
    reset_jobs
    shards=()
    done_before=0
    for k in "${keyframes[@]}"; do
        k=$((10#$k))
        kk=$(pad "$k")
        shard=$out/pass1/shard_$kk.icc
        st=$out/stats/prepass_$kk.json
        log=$out/logs/prepass_$kk.log
        shards+=("$shard")
        if cache_ok "$shard" && [[ -s $st ]]; then
            find_scene_hash
            if [[ $(cache_scene_hash "$shard") == "$scene_hash_now" ]]; then
                done_before=$((done_before + 1))
                continue
            fi
            echo "pass 1: $(basename "$shard") was made for another scene (or another version of it): made again"
            rm -f "$shard"
        fi
        cmd=""
        qadd "$icgrid" prepass "${common[@]}" --frame "$k" --stop-ratio "$stop_ratio" --base-rays "$base_rays" \
            --cache-out "$shard" --stats "$st" -q "${scenes[@]}"
        cmd+=" >"
        qadd "$log"
        add_job "prepass_$kk" "$log" "${cmd# } 2>&1"
    done
    ran[pass1]=${#job_cmds[@]}
    skipped[pass1]=$done_before
    backend_run pass1 "pass 1" "$done_before"
    wall[pass1]=$phase_seconds

}
