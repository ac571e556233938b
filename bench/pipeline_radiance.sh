#!/usr/bin/env bash
# bench/pipeline_radiance: issue 15's pipeline goal, the two-pass pipeline
# against Radiance's shared-ambient animation mode (rpict frame after frame,
# one -af file, as ranimate) on the lamp-lit doorway walk, both on this
# machine's cores, errors against converged reference frames:
#   soft: rpict with soft shadows (-dj 1 -ds 0.05) against icgrid's steady
#         direct light (--camera-ds 0.03), two keyframes traced whole;
#   hard: rpict's defaults (the lamp one piece at its centre: hard shadows)
#         against icgrid at the same approximation (-dj 0 --camera-ds 0.2).
# Each is one scripts/compare.sh --radiance run (docs/PIPELINE.md,
# "Comparing with Radiance"); its table is printed, its whole report is
# DIR/NAME/report.md. The speed-up is Radiance shared's makespan over the
# two passes' up to their last frame (Radiance makes no BFM or video).
#
# usage: bench/pipeline_radiance.sh [OUTDIR]    (make bench runs it)
# env: PIPELINE_RADIANCE_CASES ("soft hard")
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=bench/lib.sh
. bench/lib.sh
out=$(bench_out "${1:-$(mktemp -d)}")
export ICGRID=${ICGRID:-$PWD/bin/icgrid}

ambient=(-x 160 -y 120 -ab 2 -aa .15 -ad 512 -as 128 -ar 64)
walk=(scenes/doorway/walk.vf scenes/doorway/doorway.rad)
declare -A rpict_opts icgrid_opts
rpict_opts[soft]="-dj 1 -ds 0.05" icgrid_opts[soft]="--camera-ds 0.03"
rpict_opts[hard]="" icgrid_opts[hard]="-dj 0 --camera-ds 0.2"

echo "## bench/pipeline_radiance ($(date -u +%Y-%m-%d), $(nproc) cores): the doorway walk, ${ambient[*]}"
for name in ${PIPELINE_RADIANCE_CASES:-soft hard}; do
    dir=$out/$name
    rm -rf "$dir"
    read -ra extra <<<"${icgrid_opts[$name]}"
    args=(--radiance --no-rpict-check --out "$dir" --keyframes 2 --stop-ratio 1000 "${extra[@]}")
    [[ -z ${rpict_opts[$name]} ]] || args+=(--rpict-opts "${rpict_opts[$name]}")
    echo
    echo "### $name: rpict ${rpict_opts[$name]:-with its defaults}, icgrid ${icgrid_opts[$name]}"
    echo
    scripts/compare.sh "${args[@]}" "${ambient[@]}" "${walk[@]}" >"$dir.log" 2>&1 ||
        {
            echo "bench/pipeline_radiance: scripts/compare.sh failed; its output: $dir.log" >&2
            tail -n 5 "$dir.log" >&2
            exit 1
        }
    # the report's table: from its header row to the first blank line
    sed -n '/^| *| icgrid single pass/,/^$/p' "$dir/report.md"
    tail -n 1 "$dir.log"
done
