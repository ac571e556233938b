#!/usr/bin/env bash
# The per-material comparison with rpict at -ab 1 (tests/radiance/spheres.sh):
# every material's sphere in the uniform glow, band by band, within 3%: the
# diffuse parts' indirect light (every bounce of an opaque sphere sees the
# glow), faint rough lobes (specularity at most -st, 0.15), which are not
# sampled but taken with the diffuse part's indirect light as Radiance does,
# and what trans and refracting spheres send through from their inside.
# Prints the table. GLOSS_SIZE sets the size (both render at 8 x it).
set -euo pipefail
cd "$(dirname "$0")/../.."
# shellcheck source=tests/radiance/spheres.sh
. tests/radiance/spheres.sh # checks ICGRID and TOOLS, finds rpict
for mat in "${materials[@]}"; do
    [[ $mat == *"$only"* ]] || continue
    one_sphere "glow -ab 1" "${environments[0]#*:}" "$mat" "-ab 1 -aa 0 -ad 64 -as 0" "-ab 1 -aa 0" 0.03
done
exit $failed
