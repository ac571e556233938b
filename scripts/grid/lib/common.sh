# scripts/grid/lib/common.sh: small helpers every part of the pipeline uses
# (numbers, quoting of job lines, time, paths, icgrid's statistics files, the
# list of jobs a phase hands its backend). Sourced by scripts/grid/pipeline.
# shellcheck shell=bash

is_number() {
    [[ $1 =~ ^[-+]?([0-9]+([.][0-9]*)?|[.][0-9]+)([eE][-+]?[0-9]+)?$ ]]
}

is_count() {
    [[ $1 =~ ^[0-9]+$ ]] && ((10#$1 > 0))
}

# The number of values a rendering option takes; -1 for an option this script
# does not know (it then takes the numbers that follow it), -2 for the options
# the pipeline sets itself for every job.
opt_arity() {
    case $1 in
        -vtv | -q | --quiet | --allow-commands) echo 0 ;;
        -vh | --view-horiz | -vv | --view-vert | -vs | --view-shift | -vl | --view-lift | \
            -pa | --pixel-aspect | -ab | --ambient-bounces | -aa | --ambient-accuracy | \
            -ar | --ambient-resolution | -ad | --ambient-divisions | -as | --ambient-supersamples | \
            -lr | --max-reflections | --spp | --samples | --camera-ds | \
            -ds | --source-subdivision | -dj | --source-jitter | -dt | --source-threshold | \
            -dc | --source-certainty | --coarse-shadows | -pj | --pixel-jitter | \
            --seed | -n | --threads | --aov | --exposure | --max-scene-bytes | --max-primitives) echo 1 ;;
        -vp | --view-point | -vd | --view-dir | -vu | --view-up | -av | --ambient-value) echo 3 ;;
        -vf | --view-file | --frame | -o | --output | --png | --stats | --cache-in | --cache-out | \
            -af | --ambient-file | --preview) echo -2 ;;
        *) echo -1 ;;
    esac
}

# The short name of a rendering option (icgrid's long aliases folded).
opt_canon() {
    case $1 in
        --view-horiz) echo -vh ;;
        --view-vert) echo -vv ;;
        --view-shift) echo -vs ;;
        --view-lift) echo -vl ;;
        --view-point) echo -vp ;;
        --view-dir) echo -vd ;;
        --view-up) echo -vu ;;
        --pixel-aspect) echo -pa ;;
        --ambient-bounces) echo -ab ;;
        --ambient-accuracy) echo -aa ;;
        --ambient-resolution) echo -ar ;;
        --ambient-divisions) echo -ad ;;
        --ambient-supersamples) echo -as ;;
        --ambient-value) echo -av ;;
        --max-reflections) echo -lr ;;
        --samples) echo --spp ;;
        --source-subdivision) echo -ds ;;
        --source-jitter) echo -dj ;;
        --source-threshold) echo -dt ;;
        --source-certainty) echo -dc ;;
        --pixel-jitter) echo -pj ;;
        --threads) echo -n ;;
        --quiet) echo -q ;;
        *) echo "$1" ;;
    esac
}

# cmd+=WORDS: appends words to the job line $cmd, in POSIX single quotes where
# needed (GNU parallel hands the line to a shell).  No subshells: a pass 2 of
# thousands of frames builds its job lines quickly.
qadd() {
    local w
    for w in "$@"; do
        if [[ $w =~ ^[A-Za-z0-9_./=:,+%@-]+$ ]]; then
            cmd+=" $w"
        else
            cmd+=" '${w//\'/\'\\\'\'}'"
        fi
    done
}

plural() { # N WORD: "1 WORD", "N WORDs"
    if (($1 == 1)); then
        printf "%s %s" "$1" "$2"
    else
        printf "%s %ss" "$1" "$2"
    fi
}

now() {
    printf '%s' "${EPOCHREALTIME/,/.}"
}

elapsed() {
    awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'
}

abspath() {
    local p=$1
    if [[ $p != /* ]]; then
        p=$PWD/$p
    fi
    # Tidy ./ and a/../ without requiring the path to exist.
    local -a parts=() kept=()
    local part
    IFS=/ read -ra parts <<<"$p"
    for part in "${parts[@]}"; do
        case $part in
            "" | .) ;;
            ..) ((${#kept[@]})) && unset 'kept[${#kept[@]}-1]' ;;
            *) kept+=("$part") ;;
        esac
    done
    local IFS=/
    printf '/%s' "${kept[*]}"
}

# The first number of "KEY": in a JSON file, optionally inside the object that
# starts where the regular expression ANCHOR matches (up to its first '}').
# Prints nothing when there is none.  (The stats files are icgrid's own,
# flat JSON; this is not a JSON parser.)
jnum() {
    local file=$1 key=$2 anchor=${3:-}
    [[ -s $file ]] || return 0
    tr '\n' ' ' <"$file" | awk -v key="$key" -v anchor="$anchor" '{
        s = $0
        if (anchor != "") {
            if (!match(s, anchor)) exit
            s = substr(s, RSTART + RLENGTH)
            e = index(s, "}")
            if (e > 0) s = substr(s, 1, e)
        }
        if (match(s, "\"" key "\"[ \t]*:[ \t]*-?[0-9][0-9.eE+-]*")) {
            v = substr(s, RSTART, RLENGTH)
            sub(/^[^:]*:[ \t]*/, "", v)
            print v
        }
        exit
    }' || true
}

# A job's seconds: "seconds": {"total": S, ...} or "seconds": S.
job_seconds() {
    local s
    s=$(jnum "$1" total '"seconds"[ \t]*:[ \t]*[{]')
    [[ -n $s ]] || s=$(jnum "$1" seconds)
    printf '%s' "$s"
}

# One row a statistics file: seconds (total), level-0 hits and misses, records
# created ("-" where missing); one awk for all, as pass 2 has a file a frame.
stats_rows() {
    awk '
    function num(s, key,   v) {
        if (!match(s, "\"" key "\"[ \t]*:[ \t]*-?[0-9][0-9.eE+-]*")) return "-"
        v = substr(s, RSTART, RLENGTH)
        sub(/^[^:]*:[ \t]*/, "", v)
        return v
    }
    function flush(   s, t, h, m, l0) {
        if (text == "") return
        s = text
        if (match(s, /"seconds"[ \t]*:[ \t]*[{][^}]*[}]/)) t = num(substr(s, RSTART, RLENGTH), "total")
        else t = num(s, "seconds")
        h = "-"; m = "-"
        if (match(s, /"level"[ \t]*:[ \t]*0[ \t]*,[^}]*/)) {
            l0 = substr(s, RSTART, RLENGTH)
            h = num(l0, "hits")
            m = num(l0, "misses")
        }
        print t, h, m, num(s, "records_created")
        text = ""
    }
    FNR == 1 { flush() }
    { text = text $0 " " }
    END { flush() }' "$@"
}

sum_seconds() { # of the files that exist: a failed job wrote none
    local f there=()
    for f in "$@"; do
        [[ -s $f ]] && there+=("$f")
    done
    ((${#there[@]})) || {
        echo 0
        return 0
    }
    stats_rows "${there[@]}" | awk '$1 != "-" { s += $1 } END { print s + 0 }'
}


pad() {
    printf '%04d' "$1"
}

reset_jobs() {
    job_names=()
    job_cmds=()
    job_logs=()
}

add_job() { # NAME LOG COMMAND-LINE
    job_names+=("$1")
    job_logs+=("$2")
    job_cmds+=("$3")
}

cache_ok() {
    [[ -s $1 ]] && "$icgrid" cache verify "$1" >/dev/null 2>&1
}

# The scene hash (icgrid's hash of every file the scene reads) of the scenes
# as they are now, asked of icgrid once a run by a render of one pixel, and
# of a cache file's header. A shard kept from an earlier run must carry it:
# one of another scene (the scene edited, a file copied in) is made again.
find_scene_hash() { # sets scene_hash_now (call it outside $(...), so it is asked once)
    if [[ -z ${scene_hash_now:-} ]]; then
        local probe=$out/stats/scene_probe.tmp.$$
        "$icgrid" render -vf "$view_path" --frame 0 -x 1 -y 1 "${options[@]}" -ab 0 --spp 1 -n 1 -q \
            -o "$probe.exr" --stats "$probe.json" "${scenes[@]}" >/dev/null 2>&1 || true
        scene_hash_now=$(sed -n 's/.*"scene_hash": *"\([0-9a-f]*\)".*/\1/p' "$probe.json" 2>/dev/null)
        rm -f "$probe.exr" "$probe.json"
        scene_hash_now=${scene_hash_now:-unknown}
    fi
}

cache_scene_hash() {
    "$icgrid" cache info "$1" 2>/dev/null | sed -n 's/^scene hash: *//p'
}

# What a merged cache was made from: the checksum of each shard and of the
# merged cache, one "SUM  NAME" a line (sha256sum's); compared on a rerun,
# so a merged.icc replaced by any other cache, or a shard changed, is merged
# again.
merge_record() { # MERGED SHARD...
    local merged=$1
    shift
    (cd "$(dirname "$1")" && sha256sum -- "${@##*/}") 2>/dev/null || echo "missing shards"
    (cd "$(dirname "$merged")" && sha256sum -- "$(basename "$merged")") 2>/dev/null || echo "missing merged"
}

frame_ok() {
    [[ -s $1 ]] && "$icgrid" diff "$1" "$1" >/dev/null 2>&1
}

