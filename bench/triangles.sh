#!/usr/bin/env bash
# bench/triangles: time per frame against the scene's triangle count. The
# temple at about 10^4, 10^5 and 10^6 triangles (temple_tiny.rad,
# temple_coarse.rad, temple.rad: the same building, its columns tessellated
# more finely), one frame of default.vf on one core each, icgrid against
# rpict with the same options (-lw 0), side by side in one run. icgrid's
# time is its whole job (loading the PLY meshes and building the BVH
# included); rpict's is oconv's (the octree of the same meshes as .rtm,
# scenes/temple/radiance.sh) plus rpict's. Peak memory of each, from
# /usr/bin/time when it is there.
#
# usage: bench/triangles.sh [OUTDIR]           (make bench runs it)
# env: TRIANGLES_SIZE (160: -x; -y is 3/4), TRIANGLES_VARIANTS ("tiny coarse full")
set -euo pipefail
cd "$(dirname "$0")/.."
icgrid=${ICGRID:-$PWD/bin/icgrid}
# shellcheck source=bench/lib.sh
. bench/lib.sh
out=$(bench_out "${1:-$(mktemp -d)}")
width=${TRIANGLES_SIZE:-160}
height=$((width * 3 / 4))
ambient=(-ab 2 -aa 0.2 -ad 512 -as 128 -ar 64)
# shellcheck source=tests/radiance/env.sh
. tests/radiance/env.sh
radiance_env
# peak KB of a command run through /usr/bin/time -f %M into FILE (empty without it)
timed() {
    local file=$1
    shift
    if [[ -x /usr/bin/time ]]; then
        /usr/bin/time -f %M -o "$file" "$@"
    else
        : >"$file"
        "$@"
    fi
}

declare -A scene=([tiny]=scenes/temple/temple_tiny.rad [coarse]=scenes/temple/temple_coarse.rad
    [full]=scenes/temple/temple.rad)
echo "## bench/triangles ($(date -u +%Y-%m-%d), one core each): the temple, default.vf, ${width}x$height, ${ambient[*]}"
echo
echo "| triangles | icgrid s (load s) | icgrid MiB | oconv + rpict s | rpict MiB | rpict / icgrid |"
echo "|---:|---:|---:|---:|---:|---:|"
view=$(head -1 scenes/temple/default.vf)
for v in ${TRIANGLES_VARIANTS:-tiny coarse full}; do
    rad=$(scenes/temple/radiance.sh "$v" | tail -1)
    timed "$out/$v.icgrid.mem" "$icgrid" render -vf scenes/temple/default.vf -x "$width" -y "$height" "${ambient[@]}" \
        -n 1 -q -o "$out/$v.exr" --stats "$out/$v.json" "${scene[$v]}"
    t0=$(bench_now)
    # the scene's !xform paths are relative to its folder, as rpict's users run it
    (cd "$(dirname "$rad")" && timed "$out/$v.oconv.mem" oconv -f "$(basename "$rad")") >"$out/$v.oct"
    t1=$(bench_now)
    # shellcheck disable=SC2086
    timed "$out/$v.rpict.mem" rpict $view -x "$width" -y "$height" "${ambient[@]}" -lw 0 -lr 8 "$out/$v.oct" \
        >"$out/$v.hdr"
    t2=$(bench_now)
    awk -v json="$out/$v.json" -v t0="$t0" -v t1="$t1" -v t2="$t2" -v im="$(cat "$out/$v.icgrid.mem")" \
        -v rm="$(cat "$out/$v.rpict.mem")" '
        BEGIN {
            while ((getline line < json) > 0) {
                if (line ~ /"triangles":/) { split(line, f, /[:,]/); tri = f[2] + 0 }
                if (line ~ /"seconds":/) {
                    match(line, /"load": [0-9.]+/); load = substr(line, RSTART + 8, RLENGTH - 8) + 0
                    match(line, /"total": [0-9.]+/); total = substr(line, RSTART + 9, RLENGTH - 9) + 0
                }
            }
            r = t2 - t0
            printf "| %d | %.2f (%.2f) | %s | %.2f (oconv %.2f) | %s | %.1fx |\n", tri, total, load,
                im == "" ? "-" : sprintf("%.0f", im / 1024), r, t1 - t0, rm == "" ? "-" : sprintf("%.0f", rm / 1024), r / total
        }'
done
