#!/usr/bin/env bash
# scripts/grid/compare-backends.sh: one configuration through both backends,
# the local one (job slots on this machine) and Slurm (the cluster SLURM_CONF
# or the environment names; scripts/grid/slurm-local.sh brings one up here),
# and a report with both makespans and whether the frames agree.
#
#   scripts/grid/compare-backends.sh [--out DIR] [pipeline options] PATH.vf SCENE...
#
# DIR (default out/backends) gets local/ and slurm/ (pipeline output folders)
# and report.md. Frames are compared with icgrid diff: with one thread a job
# rendering is deterministic, so they must be identical; otherwise (several
# threads share a cache) the report gives their largest relative RMSE.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)

out=out/backends
args=()
while (($#)); do
    case $1 in
        --out)
            (($# >= 2)) || { echo "compare-backends.sh: --out needs a folder" >&2; exit 2; }
            out=$2
            shift 2
            ;;
        --backend | --wait)
            echo "compare-backends.sh: $1 is this script's to set" >&2
            exit 2
            ;;
        -h | --help)
            sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
            exit 0
            ;;
        *)
            args+=("$1")
            shift
            ;;
    esac
done
icgrid=${ICGRID:-$repo/bin/icgrid}
mkdir -p "$out"

"$here/pipeline" --backend local --out "$out/local" "${args[@]}"
"$here/pipeline" --backend slurm --wait --out "$out/slurm" "${args[@]}"

same=0 total=0 worst=0
for f in "$out"/local/frames/frame_*.exr; do
    g=$out/slurm/frames/$(basename "$f")
    total=$((total + 1))
    rel=$("$icgrid" diff "$f" "$g" 2>/dev/null | awk '$1 == "relative_rmse" { print $2 }')
    [[ -n $rel ]] || rel=inf
    if awk -v r="$rel" 'BEGIN { exit !(r == 0) }'; then
        same=$((same + 1))
    fi
    worst=$(awk -v a="$worst" -v b="$rel" 'BEGIN { print (b == "inf" || b + 0 > a + 0) ? b : a }')
done
merged="no merged cache (single pass)"
if [[ -s $out/local/merged.icc ]]; then
    if cmp -s "$out/local/merged.icc" "$out/slurm/merged.icc"; then merged="identical"; else merged="different"; fi
fi
field() { sed -n "s/^$2=//p" "$1/summary.txt"; }

{
    echo "# icgrid pipeline: the local backend against Slurm"
    echo
    echo "Written by scripts/grid/compare-backends.sh on $(date '+%Y-%m-%d %H:%M:%S');"
    echo "options: \`${args[*]}\`."
    echo
    echo "| | local | Slurm |"
    echo "|---|---:|---:|"
    echo "| makespan (s) | $(field "$out/local" makespan_full) | $(field "$out/slurm" makespan_full) |"
    echo "| sum of job times (s) | $(field "$out/local" job_seconds) | $(field "$out/slurm" job_seconds) |"
    echo "| jobs | $(field "$out/local" jobs_total) | $(field "$out/slurm" jobs_total) |"
    echo "| flicker index p95 | $(field "$out/local" flicker_p95) | $(field "$out/slurm" flicker_p95) |"
    echo
    echo "Frames identical: **$same of $total** (largest relative RMSE between the two: $worst);"
    echo "merged cache: $merged. Reports: \`local/report.md\`, \`slurm/report.md\`."
} >"$out/report.md.tmp.$$"
mv -f "$out/report.md.tmp.$$" "$out/report.md"
echo "compare-backends: makespan local $(field "$out/local" makespan_full) s, Slurm" \
    "$(field "$out/slurm" makespan_full) s; frames identical $same of $total; report: $out/report.md"
