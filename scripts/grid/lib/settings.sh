# scripts/grid/lib/settings.sh: the command line and the configuration file
# (flags win), their checks, the rendering options every job gets, the
# camera path and the scene, and the output folder with its configuration
# and its copy of icgrid. Sourced by scripts/grid/pipeline with its
# arguments; sets the globals the phases read.
# shellcheck shell=bash
# ---- command line and configuration ------------------------------------------

declare -A flag=() cfg=()
opts_flag=()
positional=()
config_file=""

need_value() {
    (($2 >= 2)) || die "$1 needs a value (see --help)"
}

while (($#)); do
    a=$1
    case $a in
        -h | --help)
            usage
            exit 0
            ;;
        --wait)
            wait_for_cluster=1
            shift
            ;;
        --finish)
            # internal: the job that ends a Slurm run (backends/slurm.sh)
            need_value "$a" $#
            finish_attempt=$2
            shift 2
            ;;
        --backend | --mode | --config | --keyframes | --jobs | --threads | --out | \
            --stop-ratio | --base-rays | -x | -y | --width | --height | -n | \
            --partition | --account | --mem | --time | --array-limit | --retries)
            need_value "$a" $#
            case $a in
                --partition) flag[SLURM_PARTITION]=$2 ;;
                --account) flag[SLURM_ACCOUNT]=$2 ;;
                --mem) flag[SLURM_MEM]=$2 ;;
                --time) flag[SLURM_TIME]=$2 ;;
                --array-limit) flag[ARRAY_LIMIT]=$2 ;;
                --retries) flag[RETRIES]=$2 ;;
                --backend) flag[BACKEND]=$2 ;;
                --mode) flag[MODE]=$2 ;;
                --config) config_file=$2 ;;
                --keyframes) flag[KEYFRAMES]=$2 ;;
                --jobs) flag[JOBS]=$2 ;;
                --threads | -n) flag[THREADS]=$2 ;;
                --out) flag[OUT]=$2 ;;
                --stop-ratio) flag[STOP_RATIO]=$2 ;;
                --base-rays) flag[BASE_RAYS]=$2 ;;
                -x | --width) flag[WIDTH]=$2 ;;
                -y | --height) flag[HEIGHT]=$2 ;;
            esac
            shift 2
            ;;
        --bfm-region)
            (($# >= 5)) || die "--bfm-region needs four numbers: X0 Y0 X1 Y1"
            flag[BFM_REGION]="$2 $3 $4 $5"
            shift 5
            ;;
        --)
            shift
            positional+=("$@")
            break
            ;;
        -[a-zA-Z-]*)
            n=$(opt_arity "$a")
            if ((n == -2)); then
                die "$a is set by the pipeline for every job; it cannot be given"
            elif ((n == -1)); then
                # An option this script does not know: it takes the numbers after it.
                opts_flag+=("$a")
                shift
                while (($#)) && is_number "$1"; do
                    opts_flag+=("$1")
                    shift
                done
            else
                (($# > n)) || die "$a needs $n value(s)"
                opts_flag+=("${@:1:n+1}")
                shift $((n + 1))
            fi
            ;;
        *)
            positional+=("$a")
            shift
            ;;
    esac
done

if [[ -n $config_file ]]; then
    [[ -f $config_file ]] || die "$config_file: no such configuration file"
    lineno=0
    while IFS= read -r line || [[ -n $line ]]; do
        lineno=$((lineno + 1))
        line=${line%$'\r'}
        [[ $line =~ ^[[:space:]]*(#.*)?$ ]] && continue
        if [[ ! $line =~ ^[[:space:]]*([A-Z_0-9]+)[[:space:]]*=(.*)$ ]]; then
            die "$config_file:$lineno: not a KEY=value line: $line"
        fi
        key=${BASH_REMATCH[1]}
        val=${BASH_REMATCH[2]}
        val=${val#"${val%%[![:space:]]*}"}
        val=${val%"${val##*[![:space:]]}"}
        if [[ $val =~ ^\"(.*)\"$ || $val =~ ^\'(.*)\'$ ]]; then
            val=${BASH_REMATCH[1]}
        fi
        case $key in
            BACKEND | MODE | KEYFRAMES | JOBS | THREADS | OUT | STOP_RATIO | BASE_RAYS | WIDTH | HEIGHT | \
                OPTIONS | VIEW_PATH | SCENES | BFM_REGION | SLURM_PARTITION | SLURM_ACCOUNT | SLURM_MEM | \
                SLURM_TIME | ARRAY_LIMIT | RETRIES) cfg[$key]=$val ;;
            *) die "$config_file:$lineno: unknown setting $key (see docs/PIPELINE.md)" ;;
        esac
    done <"$config_file"
fi

setting() { # KEY DEFAULT: the flag, else the configuration file, else DEFAULT
    if [[ -n ${flag[$1]+x} ]]; then
        printf '%s' "${flag[$1]}"
    elif [[ -n ${cfg[$1]+x} ]]; then
        printf '%s' "${cfg[$1]}"
    else
        printf '%s' "$2"
    fi
}

cores=$(nproc 2>/dev/null || echo 1)
backend=$(setting BACKEND local)
mode=$(setting MODE twopass)
nkeys=$(setting KEYFRAMES 8)
jobs=$(setting JOBS "$cores")
out=$(setting OUT out/pipeline)
stop_ratio=$(setting STOP_RATIO 10)
base_rays=$(setting BASE_RAYS 128)
width=$(setting WIDTH 512)
height=$(setting HEIGHT 512)
bfm_region=$(setting BFM_REGION "")
if [[ -n $bfm_region && ! $bfm_region =~ ^[0-9]+\ [0-9]+\ [0-9]+\ [0-9]+$ ]]; then
    die "--bfm-region '$bfm_region': give four whole numbers X0 Y0 X1 Y1"
fi

case $backend in
    local | slurm) ;;
    *) die "--backend '$backend': local (job slots on this machine) or slurm" ;;
esac
# the Slurm backend's resources (docs/CLUSTER.md): CPUs a job are the threads
slurm_partition=$(setting SLURM_PARTITION "")
slurm_account=$(setting SLURM_ACCOUNT "")
slurm_mem=$(setting SLURM_MEM "")
slurm_time=$(setting SLURM_TIME "")
array_limit=$(setting ARRAY_LIMIT "$jobs")
retries=$(setting RETRIES 2)
is_count "$array_limit" || die "--array-limit must be a positive whole number, not '$array_limit'"
[[ $retries =~ ^[0-9]+$ ]] || die "--retries must be a whole number, not '$retries'"
[[ -z ${finish_attempt:-} || $finish_attempt =~ ^[0-9]+$ ]] || die "--finish takes an attempt number"
if [[ $nkeys == auto ]]; then
    # as the thesis takes N from the idle resources: the idle CPUs Slurm
    # reports (sinfo's A/I/O/T), or this machine's cores
    if [[ $backend == slurm ]]; then
        nkeys=$(sinfo -h -o %C 2>/dev/null | awk -F/ '{ n += $2 } END { print n + 0 }')
        ((nkeys > 0)) || nkeys=1
    else
        nkeys=$cores
    fi
fi

case $mode in
    twopass | singlepass) ;;
    *) die "--mode must be twopass or singlepass, not '$mode'" ;;
esac
is_count "$nkeys" || die "--keyframes must be a positive whole number, not '$nkeys'"
is_count "$jobs" || die "--jobs must be a positive whole number, not '$jobs'"
is_count "$width" || die "-x must be a positive whole number, not '$width'"
is_count "$height" || die "-y must be a positive whole number, not '$height'"
is_number "$stop_ratio" || die "--stop-ratio must be a number, not '$stop_ratio'"
is_count "$base_rays" || die "--base-rays must be a positive whole number, not '$base_rays'"
nkeys=$((10#$nkeys))
jobs=$((10#$jobs))

# Rendering options: the configuration's, then the command line's.  A repeated
# option keeps its first place and its last value (as icgrid takes the last),
# so the flags win and "--config DIR/config -ab 2" is the same run when DIR
# had -ab 2; long aliases become the short names.  -q is dropped (jobs are
# always quiet) and -n becomes the THREADS setting.
opts_cfg=()
if [[ -n ${cfg[OPTIONS]:-} ]]; then
    read -ra opts_cfg <<<"${cfg[OPTIONS]}"
fi
options=()
threads_from_opts=""
normalise_options() {
    local -a w=("$@") order=()
    local -A value=()
    local i=0 n name vals
    while ((i < ${#w[@]})); do
        n=$(opt_arity "${w[i]}")
        name=$(opt_canon "${w[i]}")
        ((n != -2)) || die "${w[i]} is set by the pipeline for every job; it cannot be in OPTIONS"
        i=$((i + 1))
        vals=""
        if ((n == -1)); then
            while ((i < ${#w[@]})) && is_number "${w[i]}"; do
                vals+=" ${w[i]}"
                i=$((i + 1))
            done
        else
            ((i + n <= ${#w[@]})) || die "$name needs $n value(s)"
            for ((; n > 0; n--, i++)); do
                vals+=" ${w[i]}"
            done
        fi
        case $name in
            -q) ;;
            -n) threads_from_opts=${vals# } ;;
            *)
                [[ -n ${value[$name]+x} ]] || order+=("$name")
                value[$name]=$vals
                ;;
        esac
    done
    local -a more
    for name in "${order[@]}"; do
        read -ra more <<<"${value[$name]}"
        options+=("$name" "${more[@]}")
    done
}
normalise_options "${opts_cfg[@]}" "${opts_flag[@]}"
for w in "${options[@]}"; do
    [[ $w != *[[:space:]]* ]] || die "rendering option values cannot contain spaces: '$w'"
done
threads=$(setting THREADS "${threads_from_opts:-$((cores / jobs > 0 ? cores / jobs : 1))}")
is_count "$threads" || die "--threads must be a positive whole number, not '$threads'"

# The camera path and the scene: the command line's, else the configuration's.
if ((${#positional[@]})); then
    ((${#positional[@]} >= 2)) || die "give the camera path PATH.vf and at least one SCENE file (see --help)"
    view_path=${positional[0]}
    scenes=("${positional[@]:1}")
else
    view_path=${cfg[VIEW_PATH]:-}
    scenes=()
    if [[ -n ${cfg[SCENES]:-} ]]; then
        read -ra scenes <<<"${cfg[SCENES]}"
    fi
    [[ -n $view_path && ${#scenes[@]} -gt 0 ]] ||
        die "give the camera path PATH.vf and at least one SCENE file (see --help)"
fi
[[ -f $view_path ]] || die "$view_path: no such camera path file"
view_path=$(abspath "$view_path")
for i in "${!scenes[@]}"; do
    [[ -f ${scenes[i]} ]] || die "${scenes[i]}: no such scene file"
    scenes[i]=$(abspath "${scenes[i]}")
done
for p in "$view_path" "${scenes[@]}" "$out"; do
    [[ $p != *[[:space:]]* ]] || die "paths with spaces are not supported: '$p'"
done
out=$(abspath "$out")

# The Slurm jobs' memory and time limit, unless given: measured from the
# statistics an earlier run left in the folder (a local run first, say, on
# a few frames): twice the largest peak memory of a job (at least 512 MB) and
# ten times the longest job (at least 10 minutes); without any, 2G and an hour.
if [[ $backend == slurm && ( -z $slurm_mem || -z $slurm_time ) ]]; then
    measured=$(cat "$out"/stats/frame_*.json "$out"/stats/prepass_*.json "$out"/stats/merge.json 2>/dev/null |
        tr '\n' ' ' | grep -o '"peak_memory_bytes": *[0-9]*\|"seconds": *{[^}]*"total": *[0-9.]*' |
        sed 's/.*"total"/"total"/' |
        awk -F: '/peak/ { if ($2 > m) m = $2 } /total/ { if ($2 > t) t = $2 }
                 END { if (m > 0) printf "%dM %d", (int(m * 2 / 1048576 / 64) + 1) * 64, int(t * 10 / 60) + 1 }' ||
        true)
    if [[ -n $measured ]]; then
        read -r mem_m min_t <<<"$measured"
        [[ -n $slurm_mem ]] || slurm_mem=$((${mem_m%M} < 512 ? 512 : ${mem_m%M}))M
        [[ -n $slurm_time ]] || slurm_time=$((min_t < 10 ? 10 : min_t)):00
    fi
fi
slurm_mem=${slurm_mem:-2G}
slurm_time=${slurm_time:-1:00:00}

# The icgrid executable.
icgrid=${ICGRID:-$repo/bin/icgrid}
if [[ $icgrid != */* ]]; then
    icgrid=$(command -v "$icgrid" || true)
fi
[[ -n $icgrid && -x $icgrid ]] || die "icgrid executable '${ICGRID:-$repo/bin/icgrid}' not found (build with make, or set ICGRID)"
icgrid=$(abspath "$icgrid")
needed_commands=(render bfm cache diff)
[[ $mode == twopass ]] && needed_commands+=(keyframes prepass merge)
for c in "${needed_commands[@]}"; do
    "$icgrid" "$c" --help >/dev/null 2>&1 || die "$icgrid has no '$c' command (rebuild it with make)"
done

# Frames of the path: its view lines, as icgrid counts them.
nframes=$(awk '$1 ~ /^-v/ || $1 == "rpict" || $1 == "rvu" || $1 == "rview" || $1 == "rtrace" || $1 == "VIEW=" { n++ }
               END { print n + 0 }' "$view_path")
((nframes > 0)) || die "$view_path: no view lines"
((nframes >= 2)) || die "$view_path: one view only; a walk-through needs two frames at least"

