#!/usr/bin/env bash
# bench/breakdown: where a pass-2 frame's time goes. For each scene, a cache
# is made from one frame (as pass 1 would), then another frame of the walk
# is rendered from it on one thread under `perf record`, and the samples are
# sorted by the function they fell in (self time, no callers) into: Embree
# (traversal and intersection), cache lookups (octree walk, weights,
# extrapolation), record creation (hemisphere bookkeeping, gradients, the
# Hessian, sizing, insertion; the rays a record traces count where they are
# spent), direct light (light pieces, their geometry and shadow rays'
# bookkeeping) and shading (everything else: materials, patterns, the film,
# the process). Skipped, saying so, where perf cannot record.
#
# usage: bench/breakdown.sh [OUTDIR]           (make bench runs it)
# env: BREAKDOWN_SCENES ("indirect doorway corridor"), BREAKDOWN_SIZE (320)
set -euo pipefail
cd "$(dirname "$0")/.."
icgrid=${ICGRID:-$PWD/bin/icgrid}
out=${1:-$(mktemp -d)}
mkdir -p "$out"
width=${BREAKDOWN_SIZE:-320}
height=$((width * 3 / 4))

if ! command -v perf >/dev/null || ! perf record -o "$out/probe.data" -q true >/dev/null 2>&1; then
    echo "bench/breakdown: perf cannot record here (install linux-perf; kernel.perf_event_paranoid <= 2); skipped"
    exit 0
fi

# name: scene, walk, the frame that fills the cache, the frame measured, ambient options
declare -A scene walk fill_frame frame ambient
scene[indirect]=scenes/checks/indirect.rad walk[indirect]=scenes/checks/indirect.vf fill_frame[indirect]=0
frame[indirect]=0 ambient[indirect]="-ab 2 -aa 0.2 -ar 256 -ad 1024 -as 256"
scene[doorway]=scenes/doorway/doorway.rad walk[doorway]=scenes/doorway/walk.vf fill_frame[doorway]=0
frame[doorway]=12 ambient[doorway]="-ab 2 -aa .15 -ad 512 -as 128 -ar 64"
scene[corridor]=scenes/corridor/corridor.rad walk[corridor]=scenes/corridor/walk.vf fill_frame[corridor]=0
frame[corridor]=4 ambient[corridor]="-ab 2 -aa .2 -ad 512 -as 128 -ar 64"

echo "## bench/breakdown ($(date -u +%Y-%m-%d), $(nproc) cores): a pass-2 frame, ${width}x$height, one thread"
echo
echo "| scene | frame s | records made | Embree | cache lookups | record creation | direct light | shading | records a lookup reads / uses, by level |"
echo "|---|---|---|---|---|---|---|---|---|"
for name in ${BREAKDOWN_SCENES:-indirect doorway corridor}; do
    base=$out/$name
    common=(-vf "${walk[$name]}" -x "$width" -y "$height" -q ${ambient[$name]})
    "$icgrid" render "${common[@]}" --frame "${fill_frame[$name]}" --cache-out "$base.icc" -o "$base.fill.exr" \
        "${scene[$name]}"
    perf record -q -F 2000 -o "$base.perf" "$icgrid" render "${common[@]}" --frame "${frame[$name]}" -n 1 \
        --cache-in "$base.icc" -o "$base.exr" --stats "$base.json" "${scene[$name]}" 2>/dev/null
    perf report -i "$base.perf" --no-children --sort dso,sym --stdio 2>/dev/null | awk -v name="$name" \
        -v json="$base.json" '
        /^#/ || !/%/ { next }
        {
            share = $1; sub(/%/, "", share); dso = $2; sym = $NF
            if (dso ~ /embree/) embree += share
            else if (sym ~ /^(icg_octree_visit|visit_list|weigh|interpolate|icg_record_weight|icg_record_distance|icg_record_extrapolate|icg_cache_lookup|icg_cache_irradiance|add_level_stats)$/) lookup += share
            else if (sym ~ /^(icg_hemisphere_record|sample_cell|supersample|gradients|ellipse|add_triangle|add_edge|find_edge|icg_hessian_|size_record|clamp_to_neighbour|visit_near|icg_octree_visit_within|icg_cache_compute|icg_cache_insert|icg_octree_insert|link_|new_link|new_entry|chunk_for|icg_record_clamp_radius|__ieee754_acos)/) create += share
            else if (sym ~ /light|piece|shadow|direct|source|jitter|coarse|corners|probe|tint|extinguish|occluded|towards_area|projected_solid/) direct += share
            else shade += share
        }
        END {
            while ((getline line < json) > 0) {
                if (line ~ /"render":/) { split(line, f, /[:,]/); for (i in f) if (f[i] ~ /"render"/) t = f[i + 1] + 0 }
                if (line ~ /"records_created"/) { match(line, /"records_created": [0-9]+/); rec = substr(line, RSTART + 19, RLENGTH - 19) }
                if (line ~ /"visited_per_lookup"/) {
                    n = split(line, parts, /"visited_per_lookup": /)
                    for (i = 2; i <= n; i++) { v = v sep (parts[i] + 0); sep = ", " }
                    n = split(line, parts, /"used_per_lookup": /); sep = ""
                    for (i = 2; i <= n; i++) { u = u sep (parts[i] + 0); sep = ", " }
                }
            }
            printf "| %s | %.2f | %s | %.0f%% | %.0f%% | %.0f%% | %.0f%% | %.0f%% | %s / %s |\n", name, t, rec, embree, lookup, create, direct, shade, v, u
        }'
done
echo
echo "(shares of the perf samples by the function they fell in; lookups per bounce level)"
