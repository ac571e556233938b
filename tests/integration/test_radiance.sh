#!/usr/bin/env bash
# icgrid's brute-force render (-aa 0) against Radiance 6.0's rpict (-aa 0
# -lw 0) on the same scenes and views: mean luminance within 3%. Scenes: the
# Cornell box, a room with a mirror, a room lit only indirectly (one and
# three bounces), a sunlit exterior, the quadrics, and a sunlit room with a
# mirror sphere, a gold sphere and a window pane (Radiance's visibility rules:
# no fireflies, every pixel within 2 x rpict's brightest), and the three kinds
# of glow (radius positive, zero, negative), spotlights, and a window with an
# illum. Prints the table.
set -euo pipefail
cd "$(dirname "$0")/../.."

size=${RADIANCE_SIZE:-32}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
failed=0
# scene view ab ad spp
cases=(
    "scenes/cornell/cornell.rad scenes/cornell/default.vf 2 64 256"
    "scenes/checks/mirror.rad scenes/checks/mirror.vf 1 128 256"
    "scenes/checks/indirect.rad scenes/checks/indirect.vf 1 128 512"
    "scenes/checks/indirect.rad scenes/checks/indirect.vf 3 32 512"
    "scenes/checks/sun.rad scenes/checks/sun.vf 1 128 128"
    "scenes/checks/quadrics.rad scenes/checks/quadrics.vf 1 128 256"
    "scenes/checks/sphere_disc.rad scenes/checks/sphere_disc.vf 3 64 256"
    "scenes/checks/sunroom.rad scenes/checks/sunroom.vf 1 256 256"
    "scenes/checks/glows.rad scenes/checks/glows.vf 1 256 256"
    "scenes/checks/spot.rad scenes/checks/spot.vf 1 256 256"
    "scenes/checks/illum.rad scenes/checks/illum.vf 1 256 256"
)
for c in "${cases[@]}"; do
    read -r scene view ab ad spp <<<"$c"
    line=$(tests/radiance/compare.sh "$scene" "$view" "$size" "$ab" "$ad" "$spp" "$out")
    ratio=$(awk '{for (i = 1; i < NF; i++) if ($i == "ratio") print $(i + 1)}' <<<"$line")
    field() { awk -v f="$1" '{for (i = 1; i < NF; i++) if ($i == f) print $(i + 1)}' <<<"$line"; }
    verdict=ok
    if ! awk -v r="$ratio" 'BEGIN { exit !(r > 0.97 && r < 1.03) }'; then
        verdict=FAIL
        failed=1
    fi
    # no fireflies: no pixel far above rpict's brightest (a path that has
    # bounced diffusely must not count the sun it finds through a mirror)
    if ! awk -v a="$(field icgrid_max)" -v b="$(field reference_max)" 'BEGIN { exit !(a <= 2 * b) }'; then
        verdict="FAIL (brightest pixel above 2 x rpict's)"
        failed=1
    fi
    echo "radiance: -ab $ab $line $verdict"
done
exit $failed
