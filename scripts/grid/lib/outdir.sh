# scripts/grid/lib/outdir.sh: the output folder: its lock, the configuration
# it keeps (a run of another configuration is refused), its folders, and
# the copy of icgrid every job of the run uses. Sourced by
# scripts/grid/pipeline after lib/settings.sh and the backend.
# shellcheck shell=bash

# ---- the output folder and its configuration ---------------------------------

signature() { # the settings the outputs depend on, one a line
    printf 'MODE=%s\nVIEW_PATH=%s\nSCENES=%s\nWIDTH=%s\nHEIGHT=%s\nOPTIONS=%s\n' \
        "$mode" "$view_path" "${scenes[*]}" "$width" "$height" "${options[*]}"
    if [[ $mode == twopass ]]; then
        printf 'KEYFRAMES=%s\nSTOP_RATIO=%s\nBASE_RAYS=%s\n' "$nkeys" "$stop_ratio" "$base_rays"
    fi
}

mkdir -p "$out"
exec 9>"$out/.lock"
flock -n 9 || die "another pipeline is running in $out"
run_name=$(basename "$out") # what the jobs of the run are called (icgrid-RUN-PHASE)
# a backend may have jobs of this folder's run still going (Slurm's)
backend_busy

if [[ -f $out/config ]]; then
    old=$(grep -E '^(MODE|VIEW_PATH|SCENES|WIDTH|HEIGHT|OPTIONS|KEYFRAMES|STOP_RATIO|BASE_RAYS)=' "$out/config" || true)
    if [[ $old != "$(signature)" ]]; then
        {
            echo "pipeline: $out holds a run with another configuration:"
            diff <(printf '%s\n' "$old") <(signature) | sed -n 's/^</  was/p; s/^>/  now/p' || true
            echo "pipeline: choose another --out, or remove $out to start again"
        } >&2
        exit 2
    fi
fi
config_tmp=$out/config.tmp.$$
{
    echo "# icgrid pipeline configuration: scripts/grid/pipeline --config $out/config"
    echo "# repeats (or finishes) the run; flags given with it win."
    signature
    printf 'BACKEND=%s\nJOBS=%s\nTHREADS=%s\nOUT=%s\n' "$backend" "$jobs" "$threads" "$out"
    [[ -z $bfm_region ]] || printf 'BFM_REGION=%s\n' "$bfm_region"
    if [[ $backend == slurm ]]; then
        printf 'SLURM_MEM=%s\nSLURM_TIME=%s\nARRAY_LIMIT=%s\nRETRIES=%s\n' "$slurm_mem" "$slurm_time" \
            "$array_limit" "$retries"
        [[ -z $slurm_partition ]] || printf 'SLURM_PARTITION=%s\n' "$slurm_partition"
        [[ -z $slurm_account ]] || printf 'SLURM_ACCOUNT=%s\n' "$slurm_account"
    fi
} >"$config_tmp"
mv -f "$config_tmp" "$out/config"

mkdir -p "$out/frames" "$out/png" "$out/stats" "$out/logs"
[[ $mode == twopass ]] && mkdir -p "$out/pass1"
# Temporaries a killed job left behind (the tools write NAME.tmp.PID.N);
# not while a Slurm run's last job runs here, whose jobs are all done.
[[ -n ${finish_attempt:-} ]] || find "$out" -maxdepth 2 -name '*.tmp.*' -type f -delete

# Every job of a run uses one executable: a copy in the output folder (as a
# grid job stages its binary), so rebuilding bin/icgrid during a run changes
# nothing under it.
icgrid_source=$icgrid
mkdir -p "$out/bin"
if ! cmp -s "$icgrid_source" "$out/bin/icgrid"; then
    cp "$icgrid_source" "$out/bin/icgrid.tmp.$$"
    chmod 755 "$out/bin/icgrid.tmp.$$"
    mv -f "$out/bin/icgrid.tmp.$$" "$out/bin/icgrid"
fi
icgrid=$out/bin/icgrid
for c in "${needed_commands[@]}"; do
    "$icgrid" "$c" --help >/dev/null 2>&1 ||
        die "the copy of $icgrid_source does not run '$c --help' (was it being rebuilt? run again)"
done


