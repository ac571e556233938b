# scripts/grid/backends/slurm.sh: the Slurm backend (docs/CLUSTER.md). The
# submitting command builds each phase's job lines as the local backend's
# and hands them to Slurm at once, chained by dependencies, then returns:
#   pass 1   a job array, a task a keyframe
#   merge    one job after every pass-1 task (afterany), merging the shards
#            that exist (backends/merge-existing.sh)
#   pass 2   a job array over the frames still to render, at most
#            ARRAY_LIMIT at once (%K), after the merge (afterok)
#   finish   one job after every pass-2 task (afterany): the pipeline again
#            (--finish N), which resubmits the frames still missing (up to
#            RETRIES times), then measures flicker and writes the report
# Every task runs one job line (backends/slurm-task.sh), under the run's
# name (icgrid-RUN-PHASE) with a log per task (logs/slurm/PHASE-JOB_TASK.log);
# the job ids go to slurm/jobs, which --status and --cancel read.
# shellcheck shell=bash

backend_async=1
declare -A slurm_job=() # PHASE -> the job ids this command submitted for it

backend_check() {
    local c
    for c in sbatch squeue scancel sinfo; do
        command -v "$c" >/dev/null ||
            die "Slurm's $c is not on PATH (on this machine: scripts/grid/slurm-local.sh start, then . its env)"
    done
    sinfo -h -o %P >/dev/null 2>&1 ||
        die "Slurm does not answer (sinfo failed): is the cluster up, SLURM_CONF right? (scripts/grid/slurm-local.sh status)"
}

# slurm_live_jobs OUT: the job ids of OUT's run that Slurm still has queued or running
slurm_live_jobs() {
    local f=$1/slurm/jobs ids
    [[ -s $f ]] || return 1
    ids=$(awk '{ print $2 }' "$f" | paste -sd, -)
    squeue -h -j "$ids" -o '%i' 2>/dev/null | grep . || return 1
}

backend_busy() {
    [[ -n ${finish_attempt:-} ]] && return 0 # the run's own last job
    local live
    if live=$(slurm_live_jobs "$out"); then
        die "jobs of the run in $out are still in Slurm ($(echo "$live" | paste -sd' ' -)): see --status $out, or --cancel $out"
    fi
    return 0
}

# the largest array Slurm takes (MaxArraySize - 1 is the highest index)
slurm_max_array() {
    local m
    m=$(scontrol show config 2>/dev/null | awk -F= '/^MaxArraySize/ { gsub(/ /, "", $2); print $2 }')
    [[ $m =~ ^[0-9]+$ ]] && ((m > 1)) || m=1001
    echo $((m - 1))
}

slurm_resources() { # into the array sbatch_args: what every job asks for
    sbatch_args=(--parsable --cpus-per-task="$threads" --mem="$slurm_mem" --time="$slurm_time")
    [[ -z $slurm_partition ]] || sbatch_args+=(--partition="$slurm_partition")
    [[ -z $slurm_account ]] || sbatch_args+=(--account="$slurm_account")
    return 0
}

slurm_dependency() { # PHASE: what its jobs wait for
    local ids=""
    case $1 in
        merge) ids=${slurm_job[pass1]:-} && [[ -n $ids ]] && echo "afterany:$ids" ;;
        pass2) ids=${slurm_job[merge]:-} && [[ -n $ids ]] && echo "afterok:$ids" ;;
    esac
    return 0
}

slurm_record() { # PHASE ID
    slurm_job[$1]=${slurm_job[$1]:+${slurm_job[$1]}:}$2
    echo "$1 $2" >>"$out/slurm/jobs"
}

backend_run() {
    local phase=$1 label=$2 done_before=$3 n=${#job_cmds[@]}
    phase_seconds=0.0
    if ((n == 0)); then
        echo "$label: 0 jobs to submit ($done_before already done)"
        return 0
    fi
    mkdir -p "$out/slurm" "$out/logs/slurm"
    # a file per submission: the tasks of an earlier one may still read theirs
    local jobs_file
    jobs_file=$out/slurm/$phase.$(date +%s%N).jobs
    printf '%s\n' "${job_cmds[@]}" >"$jobs_file.tmp.$$"
    mv -f "$jobs_file.tmp.$$" "$jobs_file"
    cp -f "$jobs_file" "$out/logs/$phase.jobs"
    local dep max first=0 last id limit="" submitted=()
    dep=$(slurm_dependency "$phase")
    max=$(slurm_max_array)
    [[ $phase == pass2 ]] && limit="%$array_limit"
    slurm_resources
    [[ -z $dep ]] || sbatch_args+=(--dependency="$dep" --kill-on-invalid-dep=yes)
    # arrays of at most MaxArraySize tasks: a chunk's tasks read lines from
    # its offset on (slurm-task.sh's second argument)
    while ((first < n)); do
        last=$((first + max < n ? first + max : n))
        id=$(sbatch "${sbatch_args[@]}" --job-name="icgrid-$run_name-$phase" --array="0-$((last - first - 1))$limit" \
            --output="$out/logs/slurm/$phase-%A_%a.log" "$here/backends/slurm-task.sh" "$jobs_file" "$first") ||
            die "sbatch refused the $label jobs (see the message above)"
        id=${id%%;*}
        slurm_record "$phase" "$id"
        submitted+=("$id")
        first=$last
    done
    echo "$label: $(plural "$n" job) submitted as Slurm job array ${submitted[*]}" \
        "($done_before already done)${dep:+, after ${dep%%:*} ${dep#*:}}"
}

# The job that ends the run, after whatever this command submitted; false
# when it submitted nothing (everything was done: the caller finishes here).
slurm_submit_finish() {
    local attempt=$1 after=() p
    for p in pass1 merge pass2; do
        [[ -z ${slurm_job[$p]:-} ]] || after+=("${slurm_job[$p]}")
    done
    ((${#after[@]})) || return 1
    local deps id
    deps=$(printf '%s:' "${after[@]}")
    slurm_resources
    sbatch_args=("${sbatch_args[@]/--cpus-per-task=*/--cpus-per-task=1}")
    id=$(sbatch "${sbatch_args[@]}" --job-name="icgrid-$run_name-finish" --dependency="afterany:${deps%:}" \
        --output="$out/logs/slurm/finish-$attempt-%j.log" \
        --wrap="exec $here/pipeline --config $out/config --finish $attempt") ||
        die "sbatch refused the finishing job"
    slurm_record finish "${id%%;*}"
    echo "finish: job ${id%%;*} (evaluate and report; frames still missing are submitted again, $retries times at most)"
    return 0
}

# The submitting command: the phases' jobs submitted, chained, then the
# finishing job; with --wait it waits for that and prints progress.
slurm_submit() {
    mkdir -p "$out/slurm" "$out/logs/slurm"
    rm -f "$out/slurm/jobs" "$out/slurm/status"
    date +%s.%N >"$out/slurm/submitted"
    render_phases
    declare -p ran skipped >"$out/slurm/counts"
    if ! slurm_submit_finish 0; then # nothing to submit: every job's output is there
        report_phases
        echo "done" >"$out/slurm/status"
        return 0
    fi
    flock -u 9 # the finishing job takes the folder's lock
    echo "pipeline: submitted; the cluster does the rest: --status $out, --cancel $out"
    ((${wait_for_cluster:-0})) && slurm_wait
    return 0
}

# The finishing job (--finish N), run by Slurm after every other job of the
# run: frames still missing are submitted again with a new finishing job,
# up to RETRIES times; then the evaluation and the report, here.
slurm_finish() {
    local attempt=$finish_attempt
    # whatever stops this job, --wait and --status learn that the run ended
    trap '[[ -s $out/slurm/status ]] || echo failed >"$out/slurm/status"' EXIT
    keyframes=()
    merged_sum=""
    # shellcheck source=/dev/null
    [[ -s $out/slurm/counts ]] && . "$out/slurm/counts"
    if [[ $mode == twopass ]]; then
        phase_keyframes # the list pass 1 used, for the report
        if ! cache_ok "$out/merged.icc"; then
            echo failed >"$out/slurm/status"
            die "the merge left no valid merged.icc (no pass-1 shard? see logs/slurm/merge-*.log and logs/prepass_*.log)"
        fi
        merged=$out/merged.icc
        merged_sum=$(sha256sum "$merged" | cut -d' ' -f1)
    fi
    phase_pass2
    if ((${#job_cmds[@]})); then # frames missing: their tasks failed or were killed
        if ((attempt >= retries)); then
            echo failed >"$out/slurm/status"
            echo "pipeline: ${#job_cmds[@]} frames still missing after $retries retries: ${job_names[*]}" >&2
            echo "pipeline: their logs: $out/logs/slurm/pass2-*.log; run the same command again to redo them" >&2
            exit 1
        fi
        echo "pipeline: ${#job_cmds[@]} frames missing after attempt $attempt (${job_names[*]}): submitted again" |
            tee -a "$out/slurm/retries"
        slurm_submit_finish "$((attempt + 1))"
        trap - EXIT # the next finishing job ends the run
        return 0
    fi
    # the report counts the jobs as the submission did, not this job's look
    # shellcheck source=/dev/null
    [[ -s $out/slurm/counts ]] && . "$out/slurm/counts"
    run_t0=$(<"$out/slurm/submitted") # the makespan runs from the submission
    for p in keyframes pass1 merge pass2; do wall[$p]="–"; done
    report_phases
    echo "done" >"$out/slurm/status"
}

backend_pipeline() {
    if [[ -n ${finish_attempt:-} ]]; then
        slurm_finish
    else
        slurm_submit
    fi
}

# progress of OUT's run: what Slurm still has, and what the folder holds
slurm_progress() {
    local frames shards live
    frames=$(find "$out/frames" -name 'frame_*.exr' 2>/dev/null | wc -l)
    shards=$(find "$out/pass1" -name 'shard_*.icc' 2>/dev/null | wc -l)
    live=$(slurm_live_jobs "$out" 2>/dev/null | wc -l)
    printf 'pass-1 shards %s, frames %s, Slurm jobs queued or running %s, status %s\n' "$shards" "$frames" "$live" \
        "$(cat "$out/slurm/status" 2>/dev/null || echo running)"
}

slurm_wait() {
    local last="" line
    while :; do
        line=$(slurm_progress)
        [[ $line == "$last" ]] || echo "pipeline: $line"
        last=$line
        case $(cat "$out/slurm/status" 2>/dev/null) in
            done) echo "pipeline: done; report: $out/report.md"; return 0 ;;
            failed) echo "pipeline: the run failed (see the message of its last job: $out/logs/slurm/finish-*.log)" >&2; exit 1 ;;
            cancelled) echo "pipeline: the run was cancelled" >&2; exit 1 ;;
        esac
        if ! slurm_live_jobs "$out" >/dev/null; then
            sleep 1 # the last job may be writing its status
            [[ -s $out/slurm/status ]] && continue
            echo "pipeline: no job of the run is left in Slurm and it did not finish; see $out/logs/slurm/" >&2
            exit 1
        fi
        sleep 2
    done
}

backend_status() {
    local f=$out/slurm/jobs phase id
    [[ -s $f ]] || die "$out: this run submitted nothing to Slurm yet"
    echo "Slurm run in $out (submitted $(date -d "@$(cut -d. -f1 "$out/slurm/submitted")" '+%Y-%m-%d %H:%M:%S'))"
    while read -r phase id; do
        local states
        states=$(squeue -h -j "$id" -o '%T' 2>/dev/null | sort | uniq -c | awk '{ printf "%s %s, ", $1, $2 }')
        printf '  %-7s job %-8s %s\n' "$phase" "$id" "${states:-finished (no task left in the queue)}"
    done <"$f"
    echo "  $(slurm_progress)"
    [[ ! -s $out/slurm/retries ]] || sed 's/^/  /' "$out/slurm/retries"
}

backend_cancel() {
    local f=$out/slurm/jobs ids
    [[ -s $f ]] || die "$out: this run submitted nothing to Slurm"
    ids=$(awk '{ print $2 }' "$f" | sort -u | paste -sd' ' -)
    # shellcheck disable=SC2086 # a list of job ids
    scancel $ids
    echo cancelled >"$out/slurm/status"
    echo "pipeline: cancelled the jobs of the run in $out: $ids"
}
