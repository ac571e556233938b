#!/usr/bin/env bash
# scripts/grid/slurm-local.sh: a one-node Slurm cluster comes up in a folder
# of its own, runs a job array with a concurrency limit and a job that
# depends on it (afterany), is left as it is by a second start, and stop
# ends exactly the daemons it started; status says so.
set -euo pipefail
cd "$(dirname "$0")/../.."
dir=$(mktemp -d)
trap 'scripts/grid/slurm-local.sh stop "$dir" >/dev/null 2>&1 || true; rm -rf "$dir"' EXIT

scripts/grid/slurm-local.sh start "$dir"
pids=$(cat "$dir"/munged.pid "$dir"/slurmctld.pid "$dir"/slurmd.pid)
scripts/grid/slurm-local.sh start "$dir" | grep -q "already running"
[[ $(cat "$dir"/munged.pid "$dir"/slurmctld.pid "$dir"/slurmd.pid) == "$pids" ]] || {
    echo "slurm-local: a second start restarted the daemons" >&2
    exit 1
}
scripts/grid/slurm-local.sh status "$dir" >/dev/null

# shellcheck source=/dev/null
. "$dir/env"
array=$(sbatch --parsable --job-name=icgrid-test --array=0-3%2 -o "$dir/task_%a.log" \
    --wrap 'echo task $SLURM_ARRAY_TASK_ID')
after=$(sbatch --parsable --job-name=icgrid-test --dependency="afterany:$array" -o "$dir/after.log" \
    --wrap "cat $dir/task_*.log | wc -l")
state=""
for ((i = 0; i < 120; i++)); do
    state=$(scontrol show job "$after" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1)
    [[ $state == COMPLETED || $state == FAILED || $state == CANCELLED ]] && break
    sleep 0.5
done
[[ $state == COMPLETED && $(tr -d ' ' <"$dir/after.log") == 4 ]] || {
    echo "slurm-local: the dependent job ended $state with '$(cat "$dir/after.log" 2>/dev/null)', not 4 tasks done" >&2
    exit 1
}

scripts/grid/slurm-local.sh stop "$dir"
for pid in $pids; do
    if kill -0 "$pid" 2>/dev/null; then
        echo "slurm-local: pid $pid still runs after stop" >&2
        exit 1
    fi
done
if scripts/grid/slurm-local.sh status "$dir" >/dev/null; then
    echo "slurm-local: status says running after stop" >&2
    exit 1
fi
echo "slurm-local: started, ran 4 array tasks (2 at a time) and a dependent job, stopped"
