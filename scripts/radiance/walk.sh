#!/usr/bin/env bash
# scripts/radiance/walk.sh: renders a camera path with Radiance 6.0's rpict,
# one frame a view line of PATH.vf, in one of Radiance's two animation modes:
#
#   shared       the frames in sequence, sharing one ambient file
#                (-af DIR/ambient.amb), as ranimate does
#   independent  every frame its own rpict job with a fresh ambient cache,
#                the jobs in parallel on this machine's cores (GNU parallel)
#
#   scripts/radiance/walk.sh --mode shared|independent [--out DIR] [--jobs J]
#       [-x W -y H] [-ab N -aa A -ar R -ad D -as S -av R G B]
#       [--rpict-opts "MORE OPTIONS"] [-q] PATH.vf SCENE.rad...
#
# rpict gets the frame's view line, -x -y, the ambient options given, -lw 0
# (every bounce counts, as in icgrid) and then --rpict-opts; every other
# option is rpict's default.  The scene files are compiled once into
# DIR/scene.oct (oconv -f, run in the first scene's folder, so that inline
# commands such as `!xform lib/x.rad` find their files as icgrid does).
# Frames: DIR/frames/frame_NNNN.hdr; rerunning renders only missing frames.
# DIR/summary.txt: mode, frames, makespan (wall clock of this run, oconv
# included), makespan_full (the last run that rendered every frame) and
# job_seconds (the sum of the frames' own times).  Exit status: 0 done,
# 1 rpict or oconv failed (the message names its log), 2 bad usage.
set -euo pipefail

die() {
    echo "walk.sh: $*" >&2
    exit 2
}
is_number() { [[ $1 =~ ^[-+]?([0-9]+([.][0-9]*)?|[.][0-9]+)([eE][-+]?[0-9]+)?$ ]]; }
is_count() { [[ $1 =~ ^[0-9]+$ ]] && ((10#$1 > 0)); }
now() { printf '%s' "${EPOCHREALTIME/,/.}"; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f\n", b - a }'; }
abs() { if [[ $1 == /* ]]; then printf '%s' "$1"; else printf '%s/%s' "$PWD" "$1"; fi; }

mode="" out=out/radiance jobs=$(nproc 2>/dev/null || echo 1) quiet=0 width=512 height=512
ambient=() extra=() positional=()
while (($#)); do
    case $1 in
        -h | --help)
            sed -n '2,24s/^# \{0,1\}//p' "${BASH_SOURCE[0]}"
            exit 0
            ;;
        --mode | --out | --jobs | --rpict-opts | -x | -y | -ab | -aa | -ar | -ad | -as)
            (($# >= 2)) || die "$1 needs a value (see --help)"
            case $1 in
                --mode) mode=$2 ;;
                --out) out=$2 ;;
                --jobs) jobs=$2 ;;
                --rpict-opts) read -ra more <<<"$2" && extra+=("${more[@]}") ;;
                -x) width=$2 ;;
                -y) height=$2 ;;
                *) is_number "$2" || die "$1 must be a number, not '$2'" && ambient+=("$1" "$2") ;;
            esac
            shift
            ;;
        -av)
            if (($# < 4)) || ! is_number "$2" || ! is_number "$3" || ! is_number "$4"; then
                die "-av needs three numbers: R G B"
            fi
            ambient+=("${@:1:4}")
            shift 3
            ;;
        -q | --quiet) quiet=1 ;;
        -*) die "unknown option $1 (rpict options go in --rpict-opts \"...\"; see --help)" ;;
        *) positional+=("$1") ;;
    esac
    shift
done
[[ $mode == shared || $mode == independent ]] || die "--mode must be shared or independent, not '$mode'"
for v in "--jobs $jobs" "-x $width" "-y $height"; do
    is_count "${v#* }" || die "${v% *} must be a positive whole number, not '${v#* }'"
done
((${#positional[@]} >= 2)) || die "give the camera path PATH.vf and at least one SCENE file (see --help)"
view_path=$(abs "${positional[0]}")
scenes=("${positional[@]:1}")
[[ -f $view_path ]] || die "$view_path: no such camera path file"
for i in "${!scenes[@]}"; do
    [[ -f ${scenes[i]} ]] || die "${scenes[i]}: no such scene file"
    scenes[i]=$(abs "${scenes[i]}")
done
for p in "$view_path" "${scenes[@]}" "$out"; do
    [[ $p != *[[:space:]]* ]] || die "paths with spaces are not supported: '$p'"
done

# rpict and oconv: on PATH, else from pyradiance (tests/radiance/env.sh).
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if ! command -v rpict >/dev/null || ! command -v oconv >/dev/null; then
    # shellcheck source=SCRIPTDIR/../../tests/radiance/env.sh
    . "$here/../../tests/radiance/env.sh"
    radiance_env || die "Radiance's rpict and oconv are needed"
fi
[[ $mode == shared ]] || command -v parallel >/dev/null || die "GNU parallel is needed for --mode independent"

# The frames: the view lines of PATH.vf, as icgrid counts them; a leading
# program name (rpict, rvu, ...) or VIEW= is dropped, the rest goes to rpict.
views=$(awk '$1 ~ /^-v/ || $1 == "rpict" || $1 == "rvu" || $1 == "rview" || $1 == "rtrace" || $1 == "VIEW=" {
                if ($1 !~ /^-/) $1 = ""
                sub(/^[ \t]+/, ""); print }' "$view_path")
nframes=$(grep -c . <<<"$views" || true)
((nframes > 0)) || die "$view_path: no view lines"
mkdir -p "$out/frames" "$out/logs" "$out/times"
out=$(cd "$out" && pwd)
exec 9>"$out/.lock"
flock -n 9 || die "another walk.sh is running in $out"

# A folder keeps the settings its frames were made with; other settings would
# mix two animations, so they are refused.
opts=(-x "$width" -y "$height" "${ambient[@]}" -lw 0 "${extra[@]}")
RPICT_OPTS=${opts[*]}
settings=$(printf 'MODE=%s\nVIEW_PATH=%s\nSCENES=%s\nOPTIONS=%s\n' "$mode" "$view_path" "${scenes[*]}" "$RPICT_OPTS")
if [[ -f $out/config && $(<"$out/config") != "$settings" ]]; then
    {
        echo "walk.sh: $out holds frames of other settings:"
        diff "$out/config" <(printf '%s\n' "$settings") | sed -n 's/^</  was/p; s/^>/  now/p' || true
        echo "walk.sh: choose another --out, or remove $out"
    } >&2
    exit 2
fi
printf '%s\n' "$settings" >"$out/config"
printf '%s\n' "$views" >"$out/views.txt"
# temporaries a killed run left: only the names this script gives them, so
# a file of the user's in --out is never touched
find "$out" -maxdepth 1 -type f -regextype posix-extended -regex '.*/scene[.]oct[.]tmp[.][0-9]+' -delete
find "$out/frames" -maxdepth 1 -type f -regextype posix-extended -regex '.*/frame_[0-9]+[.]tmp[.][0-9]+[.]hdr' -delete

t_start=$(now)

# The octree, once (oconv -f: the scene's data in the octree, no file references).
if [[ ! -s $out/scene.oct ]]; then
    first_dir=$(dirname "${scenes[0]}")
    oconv_args=()
    for s in "${scenes[@]}"; do
        if [[ $(dirname "$s") == "$first_dir" ]]; then
            oconv_args+=("$(basename "$s")")
        else
            oconv_args+=("!cd $(dirname "$s") && xform $(basename "$s")")
        fi
    done
    if ! (cd "$first_dir" && oconv -f "${oconv_args[@]}") >"$out/scene.oct.tmp.$$" 2>"$out/logs/oconv.log"; then
        rm -f "$out/scene.oct.tmp.$$"
        echo "walk.sh: oconv failed; its log: $out/logs/oconv.log" >&2
        tail -n 5 "$out/logs/oconv.log" | sed 's/^/    | /' >&2
        exit 1
    fi
    mv -f "$out/scene.oct.tmp.$$" "$out/scene.oct"
    echo "(cd $first_dir && oconv -f$(printf " '%s'" "${oconv_args[@]}" | sed "s/'\([[:alnum:]_.\/-]*\)'/\1/g")) > scene.oct" \
        >"$out/oconv.txt"
fi

# render_frame K: frame K into frames/frame_KKKK.hdr through a temporary
# name, its time into times/frame_KKKK.txt.  In shared mode every frame reads
# and extends ambient.amb (rpict locks it).
render_frame() {
    local k=$1 kk view t0 t1 status=0
    kk=$(printf '%04d' "$k")
    local hdr=$out/frames/frame_$kk.hdr tmp=$out/frames/frame_$kk.tmp.$$.hdr log=$out/logs/frame_$kk.log
    read -ra view < <(sed -n "$((k + 1))p" "$out/views.txt")
    t0=$(now)
    # shellcheck disable=SC2086  # RPICT_OPTS and AMB_OPT are lists of words
    rpict "${view[@]}" $RPICT_OPTS $AMB_OPT "$out/scene.oct" >"$tmp" 2>"$log" || status=$?
    t1=$(now)
    if ((status != 0)); then
        rm -f "$tmp"
        echo "walk.sh: rpict failed on frame $k (exit status $status); its log: $log" >&2
        tail -n 5 "$log" | sed 's/^/    | /' >&2
        return 1
    fi
    mv -f "$tmp" "$hdr"
    elapsed "$t0" "$t1" >"$out/times/frame_$kk.txt.tmp.$$" && mv -f "$out/times/frame_$kk.txt.tmp.$$" "$out/times/frame_$kk.txt"
    ((QUIET)) || echo "frame $k of $NFRAMES: $(<"$out/times/frame_$kk.txt") s"
}

missing=()
for ((k = 0; k < nframes; k++)); do
    [[ -s $out/frames/frame_$(printf '%04d' "$k").hdr ]] || missing+=("$k")
done
AMB_OPT=""
[[ $mode == independent ]] || AMB_OPT="-af $out/ambient.amb"
QUIET=$quiet NFRAMES=$nframes
export out RPICT_OPTS AMB_OPT QUIET NFRAMES
((quiet)) || echo "walk.sh: $mode, ${#missing[@]} of $nframes frames to render ($((nframes - ${#missing[@]})) already done)," \
    "rpict (view of ${view_path##*/}) $RPICT_OPTS${AMB_OPT:+ $AMB_OPT}"
if ((${#missing[@]})); then
    if [[ $mode == shared ]]; then
        for k in "${missing[@]}"; do
            render_frame "$k" || exit 1
        done
    else
        export -f render_frame now elapsed
        PARALLEL_SHELL=bash parallel --will-cite --jobs "$jobs" --halt soon,fail=1 render_frame ::: "${missing[@]}" ||
            {
                echo "walk.sh: stopped; run the same command again to render only what is missing" >&2
                exit 1
            }
    fi
fi

makespan=$(elapsed "$t_start" "$(now)")
if ((${#missing[@]} == nframes)); then
    printf 'makespan=%s\nwhen=%s\n' "$makespan" "$(date '+%Y-%m-%d %H:%M:%S')" >"$out/timing.txt"
fi
job_seconds=$(find "$out/times" -name 'frame_*.txt' -exec cat {} + | awk '{ s += $1 } END { printf "%.2f", s }')
{
    echo "mode=$mode"
    echo "frames=$nframes"
    echo "frames_rendered=${#missing[@]}"
    echo "makespan=$makespan"
    echo "makespan_full=$(sed -n 's/^makespan=//p' "$out/timing.txt" 2>/dev/null || true)"
    echo "job_seconds=$job_seconds"
    echo "jobs=$([[ $mode == shared ]] && echo 1 || echo "$jobs")"
    echo "oconv=$(cat "$out/oconv.txt" 2>/dev/null || true)"
    echo "rpict=rpict VIEW $RPICT_OPTS${AMB_OPT:+ $AMB_OPT} scene.oct"
} >"$out/summary.txt.tmp.$$"
mv -f "$out/summary.txt.tmp.$$" "$out/summary.txt"
((quiet)) || echo "walk.sh: done in $makespan s (${#missing[@]} of $nframes frames rendered; frames: $out/frames/)"
