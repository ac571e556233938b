#!/usr/bin/env bash
# bench/icache: the irradiance cache against brute force and against
# Radiance, on the test scenes (one lit only indirectly). For each scene:
#   - a converged brute-force reference (-aa 0, many samples);
#   - icgrid with the cache at -aa 0.3 0.2 0.1 0.05: time and relative RMSE;
#   - icgrid brute force at increasing --spp: time and relative RMSE;
#   - the speed-up at equal error: brute-force time scaled to the cache's
#     error (Monte Carlo error falls as 1/sqrt(time)) over the cache's time;
#   - rpict with the same -ab -aa -ar -ad -as (and -lw 0), one core, against
#     icgrid on one core (-n 1): both times and both errors.
# Relative RMSE: RMSE of luminance over the reference's mean luminance, with
# luminance clamped at 1 (visible lights' aliased edges would swamp it). The
# reference is two independent brute-force renders A and B (seeds 0, 1): the
# error of X is sqrt(rmse(X, A)^2 - rmse(A, B)^2 / 2), which removes A's own
# noise (the two are independent), so it is X's error against the truth.
# usage: bench/icache.sh [OUTDIR]     (make bench runs it)
# env: ICACHE_SIZE (128), ICACHE_REF_SPP (4096), CORNELL_RADIANCE_AA (0.2)
set -euo pipefail
cd "$(dirname "$0")/.."
: "${BUILD:=build}"
icgrid=${ICGRID:-$PWD/bin/icgrid}
imgcmp=${TOOLS:-$PWD/$BUILD/tools}/imgcmp
out=${1:-$(mktemp -d)}
mkdir -p "$out"
# shellcheck source=bench/lib.sh
. bench/lib.sh

size=${ICACHE_SIZE:-128}
ab=2
ambient=(-ar 256 -ad 1024 -as 256)
# shellcheck source=tests/radiance/env.sh
. tests/radiance/env.sh
radiance_env

ref_noise=0

bench_scene() {
    local name=$1 scene=$2 view=$3 ref_spp=$4 radiance_aa=$5
    local base="$out/$name"
    local common=(-vf "$view" -x "$size" -y "$size" -ab "$ab" -q)
    echo
    echo "### $name ($scene, ${size}px, -ab $ab, ${ambient[*]})"
    "$icgrid" render "${common[@]}" -aa 0 --spp "$ref_spp" -o "$base.ref.exr" --stats "$base.ref.json" "$scene"
    "$icgrid" render "${common[@]}" -aa 0 --spp "$ref_spp" --seed 1 -o "$base.refb.exr" "$scene"
    ref_noise=$(bench_raw_error "$base.refb.exr" "$base.ref.exr")
    echo "reference: -aa 0 --spp $ref_spp, $(bench_render_seconds "$base.ref.json") s, twice; rmse between the two $ref_noise"
    echo
    echo "| method | time s (2 threads) | rel. RMSE | level-0 hit ratio | records |"
    echo "|---|---|---|---|---|"
    local bf_t=() bf_e=()
    for spp in 16 64 256 1024; do
        "$icgrid" render "${common[@]}" -aa 0 --spp "$spp" --seed 2 -o "$base.bf$spp.exr" --stats "$base.bf$spp.json" "$scene"
        local t e
        t=$(bench_render_seconds "$base.bf$spp.json")
        e=$(bench_error "$base.bf$spp.exr" "$base.ref.exr" "$ref_noise")
        bf_t+=("$t")
        bf_e+=("$e")
        echo "| brute force --spp $spp | $t | $e | | |"
    done
    local ic_t=() ic_e=()
    for aa in 0.3 0.2 0.1 0.05; do
        "$icgrid" render "${common[@]}" -aa "$aa" "${ambient[@]}" --spp 16 \
            -o "$base.ic$aa.exr" --stats "$base.ic$aa.json" "$scene"
        local t e ratio records
        t=$(bench_render_seconds "$base.ic$aa.json")
        e=$(bench_error "$base.ic$aa.exr" "$base.ref.exr" "$ref_noise")
        ratio=$(grep -o '"level": 0, "hits": [0-9]*, "misses": [0-9]*, "hit_ratio": [0-9.]*' "$base.ic$aa.json" |
            awk '{print $NF}')
        records=$(grep -o '"records_created": [0-9]*' "$base.ic$aa.json" | awk '{print $2}')
        ic_t+=("$t")
        ic_e+=("$e")
        echo "| cache -aa $aa --spp 16 | $t | $e | $ratio | $records |"
    done
    echo
    echo "Speed-up at equal error (brute-force time at the cache's error, from the nearest brute-force point):"
    for i in 0 1 2 3; do
        awk -v te="${ic_t[$i]}" -v ee="${ic_e[$i]}" -v bts="${bf_t[*]}" -v bes="${bf_e[*]}" -v aa="$(echo 0.3 0.2 0.1 0.05 | cut -d' ' -f$((i + 1)))" '
            BEGIN { n = split(bts, bt, " "); split(bes, be, " "); best = 1
                    for (j = 1; j <= n; j++) if ((log(be[j]) - log(ee))^2 < (log(be[best]) - log(ee))^2) best = j
                    equal = bt[best] * (be[best] / ee)^2
                    printf "- -aa %s: brute force would need %.1f s for error %s: speed-up %.1fx\n", aa, equal, ee, equal / te }'
    done
    echo
    echo "Against Radiance 6.0 (one core each; rpict at 4x size box-filtered down, icgrid --spp 16):"
    echo
    echo "| -aa | rpict s | rpict rel. RMSE | icgrid -n 1 s | icgrid rel. RMSE | per-core speed-up |"
    echo "|---|---|---|---|---|---|"
    local dir file
    dir=$(cd "$(dirname "$scene")" && pwd)
    file=$(basename "$scene")
    (cd "$dir" && oconv -f "$file") > "$base.oct"
    local w h viewopts
    w=$(awk -F'[:,]' '/"width"/ {print $2 + 0}' "$base.ref.json")
    h=$(awk -F'[:,]' '/"height"/ {print $2 + 0}' "$base.ref.json")
    viewopts=$(grep -m1 -- '-v' "$view")
    for aa in $radiance_aa; do
        local t0 t1 re
        t0=$(date +%s.%N)
        # shellcheck disable=SC2086  # the view line is a list of options
        rpict $viewopts -pa 0 -x $((4 * w)) -y $((4 * h)) -ps 1 -ab "$ab" -aa "$aa" "${ambient[@]}" -lw 0 -lr 8 \
            "$base.oct" | pfilt -1 -pa 0 -x "$w" -y "$h" > "$base.rp$aa.hdr"
        t1=$(date +%s.%N)
        pvalue -h -H -df -o "$base.rp$aa.hdr" > "$base.rp$aa.raw"
        re=$(bench_error "$base.ref.exr" "$base.rp$aa.raw" "$ref_noise")
        "$icgrid" render "${common[@]}" -n 1 -aa "$aa" "${ambient[@]}" --spp 16 \
            -o "$base.ic1_$aa.exr" --stats "$base.ic1_$aa.json" "$scene"
        local it ie
        it=$(bench_render_seconds "$base.ic1_$aa.json")
        ie=$(bench_error "$base.ic1_$aa.exr" "$base.ref.exr" "$ref_noise")
        awk -v aa="$aa" -v t0="$t0" -v t1="$t1" -v re="$re" -v it="$it" -v ie="$ie" \
            'BEGIN { printf "| %s | %.2f | %s | %s | %s | %.1fx |\n", aa, t1 - t0, re, it, ie, (t1 - t0) / it }'
    done
}

echo "## bench/icache ($(date -u +%Y-%m-%d), $(nproc) cores)"
# rpict on the Cornell box spends minutes on direct light (400 s at -aa 0.2): one -aa
# there, none with CORNELL_RADIANCE_AA= (empty)
bench_scene indirect scenes/checks/indirect.rad scenes/checks/indirect.vf "${ICACHE_REF_SPP:-4096}" "0.2 0.1"
bench_scene cornell scenes/cornell/cornell.rad scenes/cornell/default.vf "${ICACHE_REF_SPP:-4096}" "${CORNELL_RADIANCE_AA-0.2}"
