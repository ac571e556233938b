# scripts/grid/backends/local.sh: the local backend, job slots on this
# machine with GNU parallel. A backend gives the phases:
#   backend_check            what it needs is there (else die)
#   backend_busy             dies when jobs of the output folder's run still go
#   backend_async            1 when backend_run only submits (the jobs run later)
#   backend_pipeline         runs the run: run_phases (the driver's), or its own way
#   backend_status, backend_cancel
#                            --status DIR and --cancel DIR
#   backend_run PHASE LABEL DONE
#                            runs the phase's queued jobs (job_names[],
#                            job_logs[], job_cmds[]: lib/common.sh), stopping
#                            at the first failure; sets phase_seconds
# shellcheck shell=bash

backend_check() {
    command -v parallel >/dev/null || die "GNU parallel is needed for the local backend (scripts/deps.sh installs it)"
}

backend_busy() { :; } # the folder's lock says it all: jobs end with the run

backend_async=0 # backend_run returns when the jobs are done

backend_pipeline() { run_phases; }

backend_status() {
    local frames
    frames=$(find "$out/frames" -name 'frame_*.exr' 2>/dev/null | wc -l)
    echo "local run in $out: $frames frames rendered; report: $([[ -s $out/report.md ]] && echo "$out/report.md" || echo none yet)"
}

backend_cancel() {
    echo "pipeline: a local run ends with its command (Ctrl-C); there is nothing to cancel in $out" >&2
}


# run_one PHASE LABEL DONE: backend_run for one job, run by bash here.
run_one() {
    local phase=$1 label=$2 done_before=$3 t0 status=0
    t0=$(now)
    printf "%s: 1 job to run (%d already done) ..." "$label" "$done_before"
    bash -c "${job_cmds[0]}" || status=$?
    phase_seconds=$(elapsed "$t0" "$(now)")
    if ((status != 0)); then
        echo " failed"
        local why="exit status $status"
        ((status > 128)) && why="signal $((status - 128))"
        echo "pipeline: $label job ${job_names[0]} failed ($why); its log: ${job_logs[0]}" >&2
        if [[ -s ${job_logs[0]} ]]; then
            tail -n 5 "${job_logs[0]}" | sed 's/^/    | /' >&2
        fi
        echo "pipeline: stopped; run the same command again to redo only what is missing" >&2
        exit 1
    fi
    echo " ${phase_seconds} s"
}

# backend_run PHASE LABEL DONE: runs job_cmds[] (shell command lines;
# job_names[] and job_logs[] beside them) on $jobs slots with GNU parallel,
# stopping at the first failure; a phase of one job (the merge, or what a
# resumed run has left) runs it straight: GNU parallel's own start, 60 ms of
# Perl, would be most of a small merge.  Prints the phase's progress line; sets phase_seconds.
job_names=()
job_cmds=()
job_logs=()
backend_run() {
    local phase=$1 label=$2 done_before=$3 n=${#job_cmds[@]}
    local t0 t1 status=0 joblog=$out/logs/$phase.joblog
    t0=$(now)
    if ((n == 0)); then
        phase_seconds=0.0
        echo "$label: 0 jobs to run ($done_before already done)"
        return 0
    fi
    printf '%s\n' "${job_cmds[@]}" >"$out/logs/$phase.jobs"
    rm -f "$joblog"
    if ((n == 1)); then
        run_one "$phase" "$label" "$done_before"
        return
    fi
    local bar=()
    if [[ -t 1 && -t 2 ]]; then
        bar=(--bar)
        echo "$label: $(plural "$n" job) to run ($done_before already done) on $(plural "$jobs" slot)"
    else
        printf "%s: %s to run (%d already done) on %s ..." "$label" "$(plural "$n" job)" "$done_before" "$(plural "$jobs" slot)"
    fi
    local perr=$out/logs/$phase.parallel.log
    ((${#bar[@]})) && perr=/dev/stderr # the bar goes to the terminal
    parallel --will-cite --jobs "$jobs" --halt soon,fail=1 --joblog "$joblog" "${bar[@]}" \
        <"$out/logs/$phase.jobs" 2>"$perr" || status=$?
    t1=$(now)
    phase_seconds=$(elapsed "$t0" "$t1")
    if ((status != 0)); then
        [[ -t 1 && -t 2 ]] || echo " failed"
        local failed=0 seq ev sig
        while IFS=$'\t' read -r seq ev sig; do
            failed=$((failed + 1))
            local i=$((seq - 1)) why="exit status $ev"
            ((sig != 0)) && why="signal $sig"
            echo "pipeline: $label job ${job_names[i]} failed ($why); its log: ${job_logs[i]}" >&2
            if [[ -s ${job_logs[i]} ]]; then
                tail -n 5 "${job_logs[i]}" | sed 's/^/    | /' >&2
            fi
        done < <(awk -F'\t' 'NR > 1 && ($7 != 0 || $8 != 0) { print $1 "\t" $7 "\t" $8 }' "$joblog" 2>/dev/null)
        if ((failed == 0)); then
            echo "pipeline: $label: GNU parallel stopped with exit status $status and no job failed (interrupted?); see $out/logs/$phase.parallel.log" >&2
        fi
        echo "pipeline: stopped; run the same command again to redo only what is missing" >&2
        exit 1
    fi
    if [[ -t 1 && -t 2 ]]; then
        echo "$label: $(plural "$n" job) in ${phase_seconds} s"
    else
        echo " ${phase_seconds} s"
    fi
}

