#!/usr/bin/env bash
# scripts/compare.sh: the single-pass and the two-pass approach on one
# walk-through (thesis Section 5.3): runs scripts/grid/pipeline in both modes
# into DIR/singlepass and DIR/twopass, then plots their BFM together
# (DIR/bfm.png) and compares time, flicker and cache reuse in DIR/report.md.
#
#   scripts/compare.sh [--out DIR] [--radiance [RADIANCE OPTIONS]]
#                      [pipeline options] PATH.vf SCENE...
#
# --radiance adds Radiance 6.0's two animation modes (scripts/radiance/walk.sh)
# as the third and fourth column: DIR/radiance_independent (every frame its
# own rpict job and ambient cache) and DIR/radiance_shared (the frames in
# sequence sharing one ambient file, as ranimate does), with the same path,
# scene, -x -y and the rendering options Radiance shares with icgrid; and
# compares every column with converged reference frames (DIR/reference/):
#   --reference-frames "K..."  the frames to compare (default first, middle, last)
#   --reference-opts "..."     icgrid render options that override the reference's
#   --no-reference             no reference frames, no RMSE rows
#   --no-rpict-check           no rpict rendering of the first reference frame
#                              (the check that both converge alike; slow: it
#                              cuts every light at every ambient ray)
#   --rpict-opts "..."         more rpict options for both Radiance modes
#   --radiance-scene "F..."    the scene files rpict reads instead of icgrid's:
#                              the same geometry where icgrid reads a format
#                              Radiance does not (the temple's PLY meshes:
#                              scenes/temple/radiance.sh makes their .rtm)
#
# Every other option goes to the pipeline as it is (not --mode).  Every run is
# idempotent, so running the comparison again redoes only what is missing.
# The icgrid executable is $ICGRID when set, else bin/icgrid of this checkout.
# docs/PIPELINE.md, "Comparing with Radiance", explains the report.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/.." && pwd)
icgrid=${ICGRID:-$repo/bin/icgrid}
pipeline=$here/grid/pipeline
walk=$here/radiance/walk.sh

die() {
    echo "compare.sh: $*" >&2
    exit 2
}
is_number() { [[ $1 =~ ^[-+]?([0-9]+([.][0-9]*)?|[.][0-9]+)([eE][-+]?[0-9]+)?$ ]]; }
now() { printf '%s' "${EPOCHREALTIME/,/.}"; }

out=out/compare
args=()
region=()
radiance=0 no_reference=0 rpict_check=1 reference_frames="" rpict_opts="" radiance_scene=()
reference_opts=() radiance_only=()
while (($#)); do
    case $1 in
        -h | --help)
            sed -n '2,24s/^# \{0,1\}//p' "${BASH_SOURCE[0]}"
            exit 0
            ;;
        --out)
            (($# >= 2)) || die "--out needs a folder"
            out=$2
            shift 2
            ;;
        --mode)
            die "--mode: the comparison runs both modes"
            ;;
        --bfm-region)
            (($# >= 5)) || die "--bfm-region needs four numbers: X0 Y0 X1 Y1"
            region=(--region "$2" "$3" "$4" "$5")
            args+=("${@:1:5}")
            shift 5
            ;;
        --radiance)
            radiance=1
            shift
            ;;
        --no-reference)
            no_reference=1
            radiance_only+=("$1")
            shift
            ;;
        --no-rpict-check)
            rpict_check=0
            radiance_only+=("$1")
            shift
            ;;
        --reference-frames | --reference-opts | --rpict-opts | --radiance-scene)
            (($# >= 2)) || die "$1 needs a value in quotes, e.g. $1 \"...\""
            case $1 in
                --reference-frames) reference_frames=$2 ;;
                --reference-opts) read -ra reference_opts <<<"$2" ;;
                --rpict-opts) rpict_opts=$2 ;;
                --radiance-scene)
                    read -ra radiance_scene <<<"$2"
                    for f in "${radiance_scene[@]}"; do [[ -f $f ]] || die "--radiance-scene: $f is not a file"; done
                    ;;
            esac
            radiance_only+=("$1")
            shift 2
            ;;
        *)
            args+=("$1")
            shift
            ;;
    esac
done
if ((!radiance && ${#radiance_only[@]})); then
    die "${radiance_only[0]} belongs to the comparison with Radiance: give --radiance too"
fi
if ((radiance)); then
    # shellcheck source=scripts/radiance/fourway.sh
    . "$here/radiance/fourway.sh"
    # shellcheck source=scripts/radiance/report.sh
    . "$here/radiance/report.sh"
    radiance_check_options
fi
mkdir -p "$out"
out=$(cd "$out" && pwd)

t0=$(now)
for mode in singlepass twopass; do
    echo "== $mode"
    "$pipeline" --mode "$mode" --out "$out/$mode" "${args[@]}"
done

series=(--series "singlepass=$out/singlepass/frames" --series "twopass=$out/twopass/frames")
if ((radiance)); then
    radiance_walks
    series+=(--series "radiance_independent=$out/radiance_independent/frames"
        --series "radiance_shared=$out/radiance_shared/frames")
fi

echo "== comparison"
if ! "$icgrid" bfm "${region[@]}" "${series[@]}" \
    --csv "$out/bfm.csv" --plot "$out/bfm.png" --index-plot "$out/flicker.png" >"$out/bfm.txt.tmp.$$" 2>"$out/bfm.log"; then
    rm -f "$out/bfm.txt.tmp.$$"
    echo "compare.sh: icgrid bfm failed; its log: $out/bfm.log" >&2
    tail -n 5 "$out/bfm.log" | sed 's/^/    | /' >&2
    exit 1
fi
mv -f "$out/bfm.txt.tmp.$$" "$out/bfm.txt"

get() { # MODE KEY: a value of the run's summary.txt
    sed -n "s/^$2=//p" "$out/$1/summary.txt" | head -n 1
}

# The makespan to compare: the last run of that mode that did every job. A
# mode whose every run was resumed (killed, then rerun for the missing jobs)
# has none: its time is estimated as the sum of its job times over its job
# slots, marked "~" (on a run from scratch the estimate is within 1%: the
# temple's single pass, 1606.6 s of jobs on 2 slots, took 809.9 s).
makespan() {
    local m slots
    m=$(get "$1" makespan_full)
    if [[ -z $m ]]; then
        # walk.sh's summary says its slots; the pipeline's are in its config
        slots=$(get "$1" jobs)
        [[ $slots =~ ^[0-9]+$ ]] || slots=$(sed -n 's/^JOBS=//p' "$out/$1/config" 2>/dev/null | head -n 1)
        [[ $slots =~ ^[0-9]+$ && $slots -gt 0 ]] || slots=1
        m=$(awk -v s="$(get "$1" job_seconds)" -v j="$slots" 'BEGIN { if (s + 0 > 0) printf "~%.1f", s / j; else print "-" }')
    fi
    printf '%s' "$m"
}
# The makespan up to the last frame, the evaluation (BFM, plots, video) left
# out: what Radiance's columns measure. A walk.sh run has no evaluation.
frames_makespan() {
    local m
    m=$(get "$1" makespan_frames_full)
    [[ -n $m ]] || m=$(makespan "$1")
    printf '%s' "$m"
}
ratio() { # A B: A / B (an estimate's ~ dropped)
    awk -v a="${1#\~}" -v b="${2#\~}" 'BEGIN { if (b + 0 > 0) printf "%.2f", a / b; else print "-" }'
}

ms_single=$(makespan singlepass)
ms_two=$(makespan twopass)
speedup=$(ratio "$ms_single" "$ms_two")

if ((radiance)); then
    ((no_reference)) || radiance_references
    radiance_report >"$out/report.md.tmp.$$"
    mv -f "$out/report.md.tmp.$$" "$out/report.md"
    t1=$(now)
    echo "compare.sh: done in $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') s;" \
        "makespans to the frames $(frames_makespan singlepass) s single, $(frames_makespan twopass) s two-pass," \
        "$(makespan radiance_independent) s Radiance independent, $(makespan radiance_shared) s Radiance shared" \
        "(two-pass $(ratio "$(makespan radiance_shared)" "$(frames_makespan twopass)")x faster); report: $out/report.md"
    exit 0
fi

work_single=$(get singlepass job_seconds)
work_two=$(get twopass job_seconds)
work_ratio=$(ratio "$work_single" "$work_two")

{
    echo "# Single pass against two passes"
    echo
    echo "Written by scripts/compare.sh on $(date '+%Y-%m-%d %H:%M:%S'): the same walk-through"
    echo "rendered with every frame's own cache (\`singlepass/\`) and from one merged cache"
    echo "filled at keyframes (\`twopass/\`). Each folder has its own \`report.md\`."
    echo
    echo "| | single pass | two passes | single / two |"
    echo "|---|---:|---:|---:|"
    echo "| makespan (s) | $ms_single | $ms_two | **$speedup** |"
    echo "| sum of job times (s) | $work_single | $work_two | $work_ratio |"
    for key in bfm_mean bfm_max bfm_p95 flicker_mean flicker_p95; do
        case $key in
            bfm_mean) label="BFM mean" ;;
            bfm_max) label="BFM max" ;;
            bfm_p95) label="BFM p95" ;;
            flicker_mean) label="flicker index mean" ;;
            flicker_p95) label="flicker index p95" ;;
        esac
        a=$(get singlepass "$key")
        b=$(get twopass "$key")
        echo "| $label | $a | $b | $(ratio "$a" "$b") |"
    done
    a=$(get singlepass hit_ratio_mean)
    b=$(get twopass hit_ratio_mean)
    echo "| mean level-0 hit ratio | $a | $b | |"
    echo
    echo "Speed-up: makespan of the single pass over that of the two passes (keyframes,"
    echo "pass 1, merge, pass 2 and evaluation all counted), each from the last run of"
    echo "that mode that did every job. Both ran on this machine's job slots one after"
    echo "the other."
    for mode in singlepass twopass; do
        if [[ $(get "$mode" jobs_run) != "$(get "$mode" jobs_total)" ]]; then
            echo "The last $mode run found $(($(get "$mode" jobs_total) - $(get "$mode" jobs_run))) of" \
                "$(get "$mode" jobs_total) jobs done already."
        fi
    done
    echo
    echo "BFM against frame, both series (\`bfm.png\`, per frame \`bfm.csv\`):"
    echo
    echo '![BFM of both approaches](bfm.png)'
    echo
    echo "The flicker index against frame (\`flicker.png\`: each frame's mean over its tiles):"
    echo
    echo '![Flicker index of both approaches](flicker.png)'
    echo
    echo '```'
    cat "$out/bfm.txt"
    echo '```'
} >"$out/report.md.tmp.$$"
mv -f "$out/report.md.tmp.$$" "$out/report.md"

t1=$(now)
echo "compare.sh: done in $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }') s;" \
    "speed-up $speedup (makespan $ms_single s single, $ms_two s two-pass)," \
    "BFM mean $(get singlepass bfm_mean) against $(get twopass bfm_mean); report: $out/report.md"
