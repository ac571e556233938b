# scripts/grid/phases/pass2.sh: pass 2 (or the single pass), one render job a frame
# (frames/frame_NNNN.exr); a frame that checks out, rendered from this
# merged cache, is not redone.
# shellcheck shell=bash

phase_pass2() {

    t0=$(now)
    reset_jobs
    done_before=0
    for ((k = 0; k < nframes; k++)); do
        kk=$(pad "$k")
        exr=$out/frames/frame_$kk.exr
        png=$out/png/frame_$kk.png
        st=$out/stats/frame_$kk.json
        stamp=$out/stats/frame_$kk.cache
        log=$out/logs/frame_$kk.log
        if [[ -s $st && -s $png ]] && frame_ok "$exr"; then
            if [[ $mode == singlepass ]] || [[ -n $merged_sum && -f $stamp && $(<"$stamp") == "$merged_sum" ]]; then
                done_before=$((done_before + 1))
                continue
            fi
        fi
        cmd=""
        if [[ $mode == twopass ]]; then
            qadd "$icgrid" render "${common[@]}" --frame "$k" --cache-in "$merged" -o "$exr" --png "$png" \
                --stats "$st" -q "${scenes[@]}"
        else
            qadd "$icgrid" render "${common[@]}" --frame "$k" -o "$exr" --png "$png" --stats "$st" -q "${scenes[@]}"
        fi
        cmd+=" >"
        qadd "$log"
        cmd+=" 2>&1"
        if [[ $mode == twopass ]]; then
            # The stamp: which merged cache the frame was rendered from: the
            # merge's checksum once it is done (a local run), else as the job
            # finds it (a Slurm run's merge may come after this line)
            if [[ -n $merged_sum ]]; then
                cmd+=" && echo $merged_sum >"
            else
                cmd+=" && sha256sum"
                qadd "$merged"
                cmd+=" | cut -d' ' -f1 >"
            fi
            qadd "$stamp.tmp.0"
            cmd+=" && mv -f"
            qadd "$stamp.tmp.0" "$stamp"
        fi
        add_job "frame_$kk" "$log" "${cmd# }"
    done
    ran[pass2]=${#job_cmds[@]}
    skipped[pass2]=$done_before
    if [[ $mode == twopass ]]; then
        backend_run pass2 "pass 2" "$done_before"
    else
        backend_run pass2 "frames" "$done_before"
    fi
    wall[pass2]=$(elapsed "$t0" "$(now)")
}
