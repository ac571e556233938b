# scripts/radiance/fourway.sh: sourced by scripts/compare.sh for --radiance.
# The Radiance columns of the four-way comparison (scripts/radiance/walk.sh in
# both modes), the converged reference frames and their check against rpict;
# scripts/radiance/report.sh writes the report from what it leaves.  It reads compare.sh's settings ($out, $args,
# $icgrid, $walk, $reference_frames, $reference_opts, $rpict_opts) and the
# pipeline's own record of a run (DIR/singlepass/config), so that Radiance gets
# exactly the path, scene, size and options icgrid was given (the scene: the
# same files, or those of --radiance-scene, the same geometry in Radiance's
# own formats).
# shellcheck shell=bash disable=SC2034,SC2154  # compare.sh's variables, and those report.sh reads

# The reference's fixed settings: every sample at the pixel's centre (as the
# frames' one sample), direct light and soft shadows converged (16 fixed light
# patterns of up to 16 x 16 pieces, every shadow ray traced).
ref_fixed=(-pj 0 --spp 16 --coarse-shadows 0 --camera-ds 0.001)
# rpict's converged answer of a frame: one sample a pixel at its centre, every
# light cut into pieces of 1/100 of their distance, jittered, none skipped.
rpict_fixed=(-ps 1 -pj 0 -dj 1 -ds 0.01 -dt 0 -dc 1 -lw 0)
# Errors are of luminance clamped at 1, what a display shows at exposure 0:
# otherwise a small overexposed window or lamp, whose aliased edge differs
# with every pixel jitter, is the whole error (on the corridor's first frame
# three window pixels made rpict's relative RMSE 1.02; clamped, 0.31).
diff_clamp=1

# The frames of a camera path, counted as icgrid and the pipeline count them.
count_views() {
    awk '$1 ~ /^-v/ || $1 == "rpict" || $1 == "rvu" || $1 == "rview" || $1 == "rtrace" || $1 == "VIEW=" { n++ }
         END { print n + 0 }' "$1"
}

# The camera path among the pipeline's arguments: the first word that is no
# option, no option's value and no number; else VIEW_PATH of --config FILE.
path_of_args() {
    local -a words=("$@")
    local i=0 conf=""
    while ((i < ${#words[@]})); do
        case ${words[i]} in
            --out | --backend | --aov) i=$((i + 1)) ;;
            --config) conf=${words[i + 1]:-} && i=$((i + 1)) ;;
            -*) ;;
            *) is_number "${words[i]}" || {
                printf '%s' "${words[i]}"
                return 0
            } ;;
        esac
        i=$((i + 1))
    done
    if [[ -n $conf && -f $conf ]]; then
        sed -n 's/^[[:space:]]*VIEW_PATH[[:space:]]*=[[:space:]]*//p' "$conf" | tr -d "\"'" | head -n 1
    fi
}

# icgrid's default of an ambient option, from `icgrid render --help`.
icgrid_default() {
    "$icgrid" render --help 2>/dev/null | sed -n "s/.*(Radiance $1, default \([0-9.eE+-]*\).*/\1/p" | head -n 1
}

# The name icgrid's help gives an option first (-aa for --ambient-accuracy,
# --spp for --samples); an option it does not list keeps its name.
icgrid_canon() {
    local n
    n=$(awk -v o="$1" '$1 ~ /^-/ { n = split($0, w, /[ ,]+/)
        for (i = 2; i <= n && w[i] ~ /^-/; i++) if (w[i] == o) { print w[2]; exit } }' <<<"$render_help")
    printf '%s' "${n:-$1}"
}

# for_options WORDS... : calls `option NAME VALUES...` for every option of a
# list; its values are the words that follow it and are numbers or no option.
for_options() {
    local -a w=("$@") vals
    local i=0 name
    while ((i < ${#w[@]})); do
        name=${w[i]}
        i=$((i + 1))
        vals=()
        while ((i < ${#w[@]})) && { is_number "${w[i]}" || [[ ${w[i]} != -* ]]; }; do
            vals+=("${w[i]}")
            i=$((i + 1))
        done
        option "$name" "${vals[@]}"
    done
}

# merge_options WORDS...: merged=(the options in the order they first appear,
# each with its last values), the rule of icgrid and rpict: the last one wins.
merge_options() {
    local -A val=()
    local -a order=() v
    local n
    option() {
        n=$(icgrid_canon "$1")
        [[ -n ${val[$n]+x} ]] || order+=("$n")
        val[$n]=${*:2}
    }
    for_options "$@"
    merged=()
    for n in "${order[@]}"; do
        read -ra v <<<"${val[$n]}"
        merged+=("$n" "${v[@]}")
    done
}

# Before anything runs: the Radiance tools, and the options of --radiance.
radiance_check_options() {
    [[ -x $icgrid ]] || die "icgrid executable '$icgrid' not found (build with make, or set ICGRID)"
    if ! command -v rpict >/dev/null; then
        # shellcheck source=SCRIPTDIR/../../tests/radiance/env.sh
        . "$repo/tests/radiance/env.sh"
        radiance_env || die "--radiance needs Radiance's rpict and oconv"
    fi
    ((!no_reference)) || [[ -z $reference_frames ]] || die "--no-reference and --reference-frames: give one of them"
    local k
    read -ra refs <<<"$reference_frames"
    for k in "${refs[@]}"; do
        [[ $k =~ ^[0-9]+$ ]] || die "--reference-frames \"$reference_frames\": give frame numbers (0 = the first view line)"
    done
    ((${#refs[@]} == 0)) || read -ra refs <<<"$(for k in "${refs[@]}"; do echo $((10#$k)); done | awk '!seen[$1]++' | xargs)"
    render_help=$("$icgrid" render --help 2>&1) || die "$icgrid render --help failed"
    option() {
        case $1 in
            -o | --output | -vf | --view-file | --frame | -x | --width | -y | --height | -af | --ambient-file | \
                --cache-in | --cache-out | --stats | --png | -q | --quiet)
                die "--reference-opts: $1 is set by the comparison itself" ;;
            -*) grep -qE -- "^  (-[-a-z]+, )?$1( |,|$)" <<<"$render_help" ||
                die "--reference-opts: $1 is not an option of icgrid render (see icgrid render --help)" ;;
            *) die "--reference-opts: '$1' is not an option" ;;
        esac
    }
    for_options "${reference_opts[@]}"
    local -a extra
    read -ra extra <<<"$rpict_opts"
    rpict "${extra[@]}" -defaults >/dev/null 2>&1 || die "--rpict-opts \"$rpict_opts\": rpict refuses these options"
    # The reference frames must be frames of the path (checked again on the run's own record).
    local path
    path=$(path_of_args "${args[@]}")
    if [[ -n $path && -f $path ]]; then
        check_reference_frames "$(count_views "$path")"
    fi
}

check_reference_frames() { # NFRAMES
    local k
    for k in "${refs[@]}"; do
        ((10#$k < $1)) || die "--reference-frames: frame $k is not on the path (frames 0 to $(($1 - 1)))"
    done
}

# The run's settings from the pipeline's record, and the options split by
# what Radiance makes of them.
read_run() {
    local conf=$out/singlepass/config
    cfgval() { sed -n "s/^$1=//p" "$conf" | head -n 1; }
    view_path=$(cfgval VIEW_PATH)
    read -ra scenes <<<"$(cfgval SCENES)"
    width=$(cfgval WIDTH)
    height=$(cfgval HEIGHT)
    jobs=$(cfgval JOBS)
    threads=$(cfgval THREADS)
    nframes=$(count_views "$view_path")
    local -a opts
    read -ra opts <<<"$(cfgval OPTIONS)"
    amb_args=() rad_args=() keep_args=() ignored=()
    declare -gA run_amb=()
    option() {
        case $1 in
            -ab | -av) amb_args+=("$@") keep_args+=("$@") ;; # to both renderers and the references
            -aa | -ar | -ad | -as) # to both renderers; the references are finer
                amb_args+=("$@")
                run_amb[$1]=$2
                ;;
            -lr | -ss | -st | -pa | -vtv | -vp | -vd | -vu | -vh | -vv | -vs | -vl) # same meaning in rpict; references too
                rad_args+=("$@") keep_args+=("$@") ;;
            -ds | -dj | -dt | -dc | -pj) rad_args+=("$@") ;; # rpict's meaning; the references set their own
            *) ignored+=("$@") ;;                            # icgrid's own options
        esac
    }
    for_options "${opts[@]}"
}

radiance_walks() {
    read_run
    local m more
    local -a cmd
    more=$(echo "${rad_args[*]} $rpict_opts" | xargs)
    declare -gA walk_cmd=()
    for m in independent shared; do
        echo "== radiance_$m"
        cmd=("$walk" --mode "$m" --out "$out/radiance_$m" --jobs "$jobs" -x "$width" -y "$height" "${amb_args[@]}")
        [[ -z $more ]] || cmd+=(--rpict-opts "$more")
        if ((${#radiance_scene[@]})); then cmd+=("$view_path" "${radiance_scene[@]}"); else cmd+=("$view_path" "${scenes[@]}"); fi
        walk_cmd[$m]="scripts/radiance/walk.sh$(printf ' %q' "${cmd[@]:1}")"
        "${cmd[@]}" ||
            {
                echo "compare.sh: scripts/radiance/walk.sh --mode $m failed (see above)" >&2
                exit 1
            }
    done
}

# One figure of `icgrid diff A B`: relative_rmse, or "mean" (prints A's and B's).
diff_figure() {
    local text
    text=$("$icgrid" diff --clamp "$diff_clamp" "$1" "$2" 2>&1) || {
        echo "compare.sh: icgrid diff $1 $2 failed:" >&2
        printf '%s\n' "$text" | sed 's/^/    | /' >&2
        exit 1
    }
    awk -v key="$3" '$1 == key { $1 = ""; sub(/^ +/, ""); print }' <<<"$text"
}

# run_cached NAME OUTPUT COMMAND...: runs the command unless OUTPUT exists and
# was made by the same command (OUTPUT.cmd); its log OUTPUT.log, its time OUTPUT.seconds.
run_cached() {
    local name=$1 output=$2 t0 t1
    shift 2
    if [[ -s $output && -f $output.cmd && $(<"$output.cmd") == "$*" ]]; then
        ref_done=$((ref_done + 1))
        return 0
    fi
    printf 'reference: %s ...' "$name"
    t0=$(now)
    if [[ $1 == rpict ]]; then
        "$@" >"$output.tmp.$$" 2>"$output.log" && mv -f "$output.tmp.$$" "$output"
    else
        "$@" >"$output.log" 2>&1
    fi || {
        rm -f "$output.tmp.$$"
        echo " failed" >&2
        echo "compare.sh: the reference $name failed; its log: $output.log" >&2
        tail -n 5 "$output.log" | sed 's/^/    | /' >&2
        exit 1
    }
    t1=$(now)
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f\n", b - a }' >"$output.seconds"
    printf '%s\n' "$*" >"$output.cmd.tmp.$$" && mv -f "$output.cmd.tmp.$$" "$output.cmd"
    echo " $(<"$output.seconds") s"
}

radiance_references() {
    check_reference_frames "$nframes"
    # by default the first, the middle and the last frame
    ((${#refs[@]})) || read -ra refs <<<"$(printf '%s\n' 0 $(((nframes - 1) / 2)) $((nframes - 1)) | awk '!seen[$1]++' | xargs)"
    # Much finer than the run's cache, unless --reference-opts says otherwise.
    local aa ad as ar
    aa=${run_amb[-aa]:-$(icgrid_default -aa)} ad=${run_amb[-ad]:-$(icgrid_default -ad)}
    as=${run_amb[-as]:-$(icgrid_default -as)} ar=${run_amb[-ar]:-$(icgrid_default -ar)}
    declare -gA ref_amb=(
        [-aa]=$(awk -v a="${aa:-0.1}" 'BEGIN { printf "%.4g", a / 3 }')
        [-ad]=$(awk -v a="${ad:-1024}" 'BEGIN { d = 4 * a; printf "%d", d < 2048 ? 2048 : d }')
        [-as]=$(awk -v a="${as:-512}" 'BEGIN { printf "%d", 4 * a }')
        [-ar]=$(awk -v a="${ar:-256}" 'BEGIN { printf "%d", 2 * a }'))
    option() {
        local n
        n=$(icgrid_canon "$1")
        [[ -z ${ref_amb[$n]+x} ]] || ref_amb[$n]=$2
    }
    for_options "${reference_opts[@]}"
    local -a ref_ambient=(-aa "${ref_amb[-aa]}" -ad "${ref_amb[-ad]}" -as "${ref_amb[-as]}" -ar "${ref_amb[-ar]}")
    merge_options "${keep_args[@]}" "${ref_ambient[@]}" "${ref_fixed[@]}" "${reference_opts[@]}"
    ref_cmd_opts=("${merged[@]}")
    mkdir -p "$out/reference"
    ref_done=0
    local k kk s f
    for k in "${refs[@]}"; do
        kk=$(printf '%04d' "$((10#$k))")
        run_cached "icgrid frame $k" "$out/reference/frame_$kk.exr" "$icgrid" render -vf "$view_path" --frame "$((10#$k))" \
            -x "$width" -y "$height" "${ref_cmd_opts[@]}" -q -o "$out/reference/frame_$kk.exr" "${scenes[@]}"
    done
    echo "reference: icgrid frames ${refs[*]} ready"
    if ((!rpict_check)); then
        diff_references
        return 0
    fi
    # rpict's converged answer of the first reference frame, the check.
    local -a view
    kk=$(printf '%04d' "$((10#${refs[0]}))")
    read -ra view < <(sed -n "$((10#${refs[0]} + 1))p" "$out/radiance_shared/views.txt")
    local -a rad_keep=()
    option() {
        if [[ $1 == -lr || $1 == -ss || $1 == -st || $1 == -pa || $1 == -v* ]]; then rad_keep+=("$@"); fi
    }
    for_options "${rad_args[@]}"
    merge_options "${view[@]}" -x "$width" -y "$height" "${rpict_fixed[@]}" "${keep_args[@]}" "${ref_ambient[@]}" \
        "${rad_keep[@]}"
    rpict_ref_cmd=(rpict "${merged[@]}" "$out/radiance_shared/scene.oct")
    run_cached "rpict frame ${refs[0]}" "$out/reference/radiance_frame_$kk.hdr" "${rpict_ref_cmd[@]}"
    echo "reference: $((${#refs[@]} + 1 - ref_done)) rendered, $ref_done already done"
    diff_references
    kk=$(printf '%04d' "$((10#${refs[0]}))")
    check_rmse=$(diff_figure "$out/reference/radiance_frame_$kk.hdr" "$out/reference/frame_$kk.exr" relative_rmse)
    read -r check_mean_rpict check_mean_icgrid <<<"$(diff_figure "$out/reference/radiance_frame_$kk.hdr" \
        "$out/reference/frame_$kk.exr" mean)"
}

# Every series' reference frames against the references.
diff_references() {
    declare -gA rmse=()
    local k kk s f
    for k in "${refs[@]}"; do
        kk=$(printf '%04d' "$((10#$k))")
        for s in singlepass twopass radiance_independent radiance_shared; do
            f=$out/$s/frames/frame_$kk.exr
            [[ $s == radiance_* ]] && f=$out/$s/frames/frame_$kk.hdr
            rmse[$s,$k]=$(diff_figure "$f" "$out/reference/frame_$kk.exr" relative_rmse)
        done
    done
}
