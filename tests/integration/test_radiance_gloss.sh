#!/usr/bin/env bash
# timeout: 400
# The per-material comparison with rpict at -ab 0 (tests/radiance/spheres.sh),
# band by band (tests/tools/bands: centre, middle and rim of a sphere seen
# from far away), each band's mean luminance within 2% of rpict's: every
# material in a uniform glow (lobes sampled, at rpict's -ss 1 and at -ss 4;
# a lobe of specularity at most -st, 0.15, is not sampled, so it is black
# in both), under a small lamp (lobes evaluated for light samples), and the
# materials that let light through (trans, glass, dielectric, interface)
# also lit from behind. -ab 1 is test_radiance_ab1.sh. Prints the table.
# GLOSS_SIZE sets the size (both render at 8 x it), GLOSS_ONLY a word the
# materials tried must contain.
set -euo pipefail
cd "$(dirname "$0")/../.."
# shellcheck source=tests/radiance/spheres.sh
. tests/radiance/spheres.sh # checks ICGRID and TOOLS, finds rpict

for env in "${environments[@]}"; do
    name=${env%%:*}
    for ss in 1 4; do
        [[ $name != glow && $ss == 4 ]] && continue # no lobe samples to weigh under a lamp alone
        for mat in "${materials[@]}"; do
            [[ $mat == *"$only"* ]] || continue
            [[ $name == backlight && $mat =~ ^(plastic|metal|mirror) ]] && continue # lit from behind: what goes through
            if [[ $name == backlight ]]; then
                # Radiance widens the transmitted lobe by each light
                # sample's solid angle (normal.c), so what it gives depends
                # on how the lamp is cut: both take it whole, at its centre.
                # The lamp lights a spot on the sphere's far side, which a
                # rough front sees through its lobe: both take 16 lobe rays
                # a hit (-ss 16, averaged), and icgrid 16 samples a pixel at
                # its centre (its 4 x 4 lobe rays are the same set in every
                # pixel, so one sample a pixel would see that spot alike
                # everywhere: 9% too bright at the centre at 16 samples,
                # 3% at 64, 0.6% at 256), at a third of the size
                # (under the sanitizers, whose builds run several times
                # slower, 16 samples, and the bias they leave allowed: 10%)
                whole=$size spp=256 tolerance=0.02
                [[ ${SANITIZED:-0} == 1 ]] && spp=16 tolerance=0.1
                size=$(( size / 3 > 16 ? size / 3 : 16 ))
                one_sphere "$name -ss 16" "${env#*:}" "$mat" "-ab 0 -dj 0 -ds 0 -ss 16" \
                    "-ab 0 -dj 0 -ds 0 --camera-ds 0 -ss 16 --spp $spp -pj 0" "$tolerance"
                size=$whole
            else
                one_sphere "$name -ss $ss" "${env#*:}" "$mat" "-ab 0 -dj 1 -ds 0.01 -ss $ss" "-ab 0 -ss $ss"
            fi
        done
    done
done
exit $failed
