#!/usr/bin/env bash
# Rough reflection against Radiance 6.0's rpict, band by band: a sphere of
# metal or plastic (isotropic, and plastic2/metal2) seen from far away
# (tests/tools/bands: centre, middle and rim of the sphere), -ab 0, in a
# uniform glow (the lobe sampled, at rpict's -ss 1 and at -ss 4, and at
# -ab 1 for every material, within 3%) and lit by
# a small lamp (the lobe evaluated for light samples); spheres of trans
# also lit from behind (what goes through: diffusely, straight on, and in
# the transmitted lobe). A lobe of specularity
# at most -st (0.15) is not sampled, so in the glow at -ab 0 it is black in
# both, and at -ab 1 it joins the diffuse part's indirect light. Each band's
# mean luminance within 2% of rpict's. Prints the table. GLOSS_SIZE sets the
# size (both render at 8 x it).
set -euo pipefail
cd "$(dirname "$0")/../.."
: "${ICGRID:?set ICGRID to bin/icgrid}" "${TOOLS:?set TOOLS to the folder of bands}"
# shellcheck source=tests/radiance/env.sh
. tests/radiance/env.sh
radiance_env

size=${GLOSS_SIZE:-48} # make bench: 128
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
view="-vtv -vp 0 -100 0 -vd 0 1 0 -vu 0 0 1 -vh 1.2732 -vv 1.2732" # the unit sphere fills 0.9 of the width
environments=(
    "glow:void glow env 0 0 4 1 1 1 0|env bubble sky 0 0 4 0 0 0 500"
    "lamp:void light lamp 0 0 3 500 500 500|lamp sphere bulb 0 0 4 -1.5 -4 1.5 0.3"
    "backlight:void light lamp 0 0 3 500 500 500|lamp sphere bulb 0 0 4 0.8 4 0.8 0.3"
)
materials=(
    "metal 0 0 5 .8 .6 .3 .9 .1"
    "metal 0 0 5 .5 .5 .5 .9 .2"
    "plastic 0 0 5 .5 .5 .5 .2 .15"
    "plastic 0 0 5 .3 .3 .3 .5 .05"
    "metal 0 0 5 .8 .8 .8 .9 0"
    "metal2 4 0 0 1 . 0 6 .8 .6 .3 .9 .05 .2"
    "plastic2 4 1 0 0.5 . 0 6 .4 .5 .6 .3 .25 .08"
    "plastic 0 0 5 .5 .5 .5 .05 .1"
    "metal 0 0 5 .6 .5 .4 .12 .15"
    "trans 0 0 7 .6 .7 .8 .04 0 .6 .8"
    "trans 0 0 7 .7 .7 .7 .03 .1 .5 .5"
    "trans 0 0 7 .5 .6 .5 0 .2 .7 .3"
    "mirror 0 0 3 .9 .8 .7"
    "glass 0 0 3 .9 .9 .85"
)
only=${GLOSS_ONLY:-} # a word the materials tried must contain (all: empty)
failed=0

# one_sphere LABEL ENV MATERIAL "RPICT OPTIONS" "ICGRID OPTIONS" [TOLERANCE]: renders the
# sphere of MATERIAL in ENV with both at 8 x the size (the same pixel
# centres: a small highlight falls alike), both with -lw 0 (a glass
# sphere's glints of the lamp come after up to 8 reflections inside it),
# and prints the ratios by band, each within TOLERANCE (default 0.02)
one_sphere() {
    local label=$1 env=$2 mat=$3 rad_opts=$4 icg_opts=$5 tolerance=${6:-0.02} scene=$out/scene.rad
    tr '|' '\n' <<<"$env" >"$scene"
    echo "void $mat" | sed 's/^void \([a-z0-9]*\)/void \1 ball_mat/' >>"$scene"
    echo "ball_mat sphere ball 0 0 4 0 0 0 1" >>"$scene"
    oconv "$scene" >"$out/scene.oct"
    # shellcheck disable=SC2086 # the view and the options are lists of words
    rpict $view -x $((8 * size)) -y $((8 * size)) -ps 1 -pj 0 -lw 0 $rad_opts "$out/scene.oct" \
        >"$out/rpict.hdr" 2>"$out/rpict.log"
    # shellcheck disable=SC2086
    "$ICGRID" render $view -x $((8 * size)) -y $((8 * size)) -lw 0 $icg_opts -q -o "$out/icgrid.exr" "$scene"
    local ic im ir rc rm rr line
    read -r _ ic _ im _ ir < <("$TOOLS/bands" "$out/icgrid.exr")
    read -r _ rc _ rm _ rr < <("$TOOLS/bands" "$out/rpict.hdr")
    line=$(awk -v a="$ic $im $ir" -v b="$rc $rm $rr" -v tol="$tolerance" 'BEGIN {
        split(a, x); split(b, y); bad = 0; s = ""
        for (i = 1; i <= 3; i++) {
            r = y[i] > 0 ? x[i] / y[i] : (x[i] > 0 ? 99 : 1)
            s = s sprintf(" %.3f", r)
            if (r < 1 - tol || r > 1 + tol) bad = 1
        }
        print s, (bad ? "FAIL" : "ok") }')
    [[ $line == *FAIL ]] && failed=1
    echo "gloss: $label $mat: icgrid / rpict centre, middle, rim$line"
}

for env in "${environments[@]}"; do
    name=${env%%:*}
    for ss in 1 4; do
        [[ $name != glow && $ss == 4 ]] && continue # no lobe samples to weigh under a lamp alone
        for mat in "${materials[@]}"; do
            [[ $mat == *"$only"* ]] || continue
            [[ $name == backlight && $mat != trans* && $mat != glass* ]] && continue # lit from behind: what goes through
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
                whole=$size
                size=$(( size / 3 > 16 ? size / 3 : 16 ))
                one_sphere "$name -ss 16" "${env#*:}" "$mat" "-ab 0 -dj 0 -ds 0 -ss 16" \
                    "-ab 0 -dj 0 -ds 0 --camera-ds 0 -ss 16 --spp 256 -pj 0"
                size=$whole
            else
                one_sphere "$name -ss $ss" "${env#*:}" "$mat" "-ab 0 -dj 1 -ds 0.01 -ss $ss" "-ab 0 -ss $ss"
            fi
        done
    done
done
# -ab 1 in the glow, every material: the diffuse parts' indirect light
# (every bounce of an opaque sphere sees the glow), faint rough lobes
# (specularity at most -st, 0.15), which are not sampled but taken with the
# diffuse part's indirect light as Radiance does, and what a trans sphere
# sends through from its inside; within 3%.
for mat in "${materials[@]}"; do
    [[ $mat == *"$only"* ]] || continue
    one_sphere "glow -ab 1" "${environments[0]#*:}" "$mat" "-ab 1 -aa 0 -ad 64 -as 0" "-ab 1 -aa 0" 0.03
done
exit $failed
