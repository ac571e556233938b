# scripts/grid/lib/outdir.sh: the output folder: its lock, the configuration
# it keeps (a run of another configuration is refused), its folders, and
# the copy of icgrid every job of the run uses. Sourced by
# scripts/grid/pipeline after lib/settings.sh and the backend.
# shellcheck shell=bash

# ---- the output folder and its configuration ---------------------------------

# Folders the pipeline makes carry a mark (.icgrid-made): temporaries are
# removed only from those, and only by the names the tools give them
# (NAME.tmp.PID.N; the scripts' own NAME.tmp.PID), so a file of the user's
# in a folder given as --out is never touched.
make_dirs() {
    local d
    for d; do
        [[ -d $d ]] && continue
        if ! mkdir -p "$d" 2>/dev/null || ! : >"$d/.icgrid-made"; then
            die "cannot make the folder $d"
        fi
    done
}

remove_temporaries() {
    local d
    for d; do
        [[ -f $d/.icgrid-made ]] || continue
        find "$d" -maxdepth 1 -type f -regextype posix-extended -regex '.*[.]tmp[.][0-9]+([.][0-9]+)?' -delete
    done
}

signature() { # the settings the outputs depend on, one a line
    printf 'MODE=%s\nVIEW_PATH=%s\nSCENES=%s\nWIDTH=%s\nHEIGHT=%s\nOPTIONS=%s\n' \
        "$mode" "$view_path" "${scenes[*]}" "$width" "$height" "${options[*]}"
    if [[ $mode == twopass ]]; then
        printf 'KEYFRAMES=%s\nSTOP_RATIO=%s\nBASE_RAYS=%s\n' "$nkeys" "$stop_ratio" "$base_rays"
    fi
}

make_dirs "$out"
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
if ! {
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
} >"$config_tmp" 2>/dev/null || ! mv -f "$config_tmp" "$out/config"; then
    rm -f "$config_tmp"
    die "cannot write $out/config (is the disk full, or the folder read-only?)"
fi

make_dirs "$out/frames" "$out/png" "$out/stats" "$out/logs" "$out/bin"
[[ $mode == twopass ]] && make_dirs "$out/pass1"
# Temporaries a killed job left behind; not while a Slurm run's last job
# runs here, whose jobs are all done.
[[ -n ${finish_attempt:-} ]] || remove_temporaries "$out" "$out"/{frames,png,stats,logs,bin,pass1}

# Every job of a run uses one executable: a copy in the output folder (as a
# grid job stages its binary), so rebuilding bin/icgrid during a run changes
# nothing under it.
icgrid_source=$icgrid
if ! cmp -s "$icgrid_source" "$out/bin/icgrid"; then
    copy_tmp=$out/bin/icgrid.tmp.$$
    if ! why=$(cp "$icgrid_source" "$copy_tmp" 2>&1 && chmod 755 "$copy_tmp" 2>&1 && mv -f "$copy_tmp" "$out/bin/icgrid" 2>&1); then
        rm -f "$copy_tmp"
        die "cannot copy $icgrid_source into $out/bin (is the disk full?): ${why##*: }"
    fi
fi
icgrid=$out/bin/icgrid
for c in "${needed_commands[@]}"; do
    "$icgrid" "$c" --help >/dev/null 2>&1 ||
        die "the copy of $icgrid_source does not run '$c --help' (was it being rebuilt? run again)"
done


