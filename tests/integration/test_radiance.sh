#!/usr/bin/env bash
# timeout: 400
# icgrid's brute-force render (-aa 0) against Radiance 6.0's rpict (-aa 0
# -lw 0) on the same scenes and views: mean luminance within 3%. Scenes: the
# Cornell box, a room with a mirror, a room lit only indirectly (one and
# three bounces), a sunlit exterior, the quadrics, and a sunlit room with a
# mirror sphere, a gold sphere and a window pane (Radiance's visibility rules:
# no fireflies, every pixel within 2 x rpict's brightest), and the three kinds
# of glow (radius positive, zero, negative), spotlights, and a window with an
# illum, a room lit by the sun through a mirror light shelf, and a room lit
# through a partition of trans panels (diffuse, clear, frosted), and a water
# tank with a glass marble and a crystal ball (dielectric, interface), and a
# round portal cut through a thick wall by antimatter, a room of patterns,
# textures and mixtures (a lamp's distribution from a data file, a picture,
# .cal functions), a room of Radiance 6's spectral patterns (spectrum on a
# lamp and a gold sphere, specfile, specfunc, specdata, specpict), and a
# scene made by the built-in generators (gensky,
# genbox -r, genprism, genblinds, xform -a). Then the
# light of virtual sources alone (-dr 1 less -dr 0, at -ab 0): a planar
# mirror's images of the sun and a lamp, with their shadows, within 3% of
# rpict's. Prints the table.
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
    "scenes/checks/lightshelf.rad scenes/checks/lightshelf.vf 1 256 256"
    "scenes/checks/trans.rad scenes/checks/trans.vf 1 256 256"
    "scenes/checks/dielectric.rad scenes/checks/dielectric.vf 1 256 256"
    "scenes/checks/antimatter.rad scenes/checks/antimatter.vf 1 256 256"
    "scenes/checks/mirror_alt.rad scenes/checks/mirror.vf 1 128 128"
    "scenes/checks/patterns.rad scenes/checks/patterns.vf 1 256 64"
    "scenes/checks/spectra.rad scenes/checks/spectra.vf 1 256 64"
    "scenes/checks/generated.rad scenes/checks/generated.vf 1 256 128"
    "scenes/checks/screen.rad scenes/checks/screen.vf 1 128 64"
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
# the virtual sources' light alone: both renderers with and without them
for c in "scenes/checks/lightshelf.rad scenes/checks/lightshelf.vf" "scenes/checks/mirror.rad scenes/checks/mirror.vf"; do
    read -r scene view <<<"$c"
    means=()
    for dr in 0 1; do
        line=$(OPTIONS="-dr $dr" tests/radiance/compare.sh "$scene" "$view" "$size" 0 64 64 "$out")
        means+=("$(awk '{for (i = 1; i < NF; i++) if ($i == "icgrid_mean" || $i == "reference_mean") printf "%s ", $(i + 1)}' <<<"$line")")
    done
    read -r i0 r0 <<<"${means[0]}"
    read -r i1 r1 <<<"${means[1]}"
    verdict=$(awk -v i0="$i0" -v r0="$r0" -v i1="$i1" -v r1="$r1" 'BEGIN {
        if (!(r1 - r0 > 0.01 * r1)) { printf "FAIL (rpict finds no light from virtual sources)"; exit }
        q = (i1 - i0) / (r1 - r0)
        printf "icgrid %.6g rpict %.6g ratio %.4f %s", i1 - i0, r1 - r0, q, (q > 0.97 && q < 1.03) ? "ok" : "FAIL" }')
    [[ $verdict == *FAIL* ]] && failed=1
    echo "radiance: virtual sources $(basename "$scene" .rad) $verdict"
done
exit $failed
