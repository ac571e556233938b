#!/usr/bin/env bash
# scripts/grid/backends/slurm-task.sh JOBS-FILE [OFFSET]: one task of a Slurm
# job array the pipeline submitted (backends/slurm.sh): runs the job line of
# JOBS-FILE that the task's index plus OFFSET names (line 1 for 0), as GNU
# parallel runs a line for the local backend. The job lines write their
# outputs under temporary names and rename them into place, so a task killed
# mid-frame leaves nothing a later run would take for done.
set -euo pipefail
jobs_file=$1 offset=${2:-0}
index=$((${SLURM_ARRAY_TASK_ID:?slurm-task.sh runs as a task of a Slurm job array} + offset))
line=$(sed -n "$((index + 1))p" "$jobs_file")
[[ -n $line ]] || {
    echo "slurm-task.sh: $jobs_file has no job $index" >&2
    exit 2
}
echo "slurm-task.sh: task $index of job ${SLURM_ARRAY_JOB_ID:-?} on $(hostname): $line" >&2
exec bash -c "$line"
