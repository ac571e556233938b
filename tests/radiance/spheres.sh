# tests/radiance/spheres.sh: what the per-material comparisons with rpict
# share (sourced by tests/integration/test_radiance_gloss.sh and
# test_radiance_ab1.sh): the environments, the materials (one of every
# type icgrid renders, several roughnesses), and one_sphere, which renders
# a sphere of one material in one environment with both and compares the
# mean luminance of its centre, middle and rim (tests/tools/bands).
# GLOSS_SIZE sets the size (both render at 8 x it), GLOSS_ONLY a word the
# materials tried must contain.
# shellcheck shell=bash
: "${ICGRID:?set ICGRID to bin/icgrid}" "${TOOLS:?set TOOLS to the folder of bands}"
# shellcheck source=tests/radiance/env.sh
. tests/radiance/env.sh
radiance_env

size=${GLOSS_SIZE:-32} # make bench: 128 (-ab 1: 96)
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
    "trans2 4 0 0 1 . 0 8 .6 .7 .6 .04 .05 .2 .6 .5"
    "mirror 0 0 3 .9 .8 .7"
    "glass 0 0 3 .9 .9 .85"
    "dielectric 0 0 5 .95 .9 .85 1.5 0"
    "dielectric 0 0 5 .5 .6 .7 1.33 0"
    "interface 0 0 8 .9 .95 .95 1.5 1 1 1 1.2"
)
only=${GLOSS_ONLY:-}
failed=0

# one_sphere LABEL ENV MATERIAL "RPICT OPTIONS" "ICGRID OPTIONS" [TOLERANCE]: renders the
# sphere of MATERIAL in ENV with both at 8 x the size (the same pixel
# centres: a small highlight falls alike), both with -lw 0 -lr 8 (a glass
# sphere's glints of the lamp come after up to 8 reflections inside it),
# and prints the ratios by band, each within TOLERANCE (default 0.02)
one_sphere() {
    local label=$1 env=$2 mat=$3 rad_opts=$4 icg_opts=$5 tolerance=${6:-0.02} scene=$out/scene.rad
    tr '|' '\n' <<<"$env" >"$scene"
    echo "void $mat" | sed 's/^void \([a-z0-9]*\)/void \1 ball_mat/' >>"$scene"
    echo "ball_mat sphere ball 0 0 4 0 0 0 1" >>"$scene"
    oconv "$scene" >"$out/scene.oct"
    local n=$((8 * size))
    if [[ $mat =~ ^(glass|dielectric|interface) && $env == *light* ]]; then
        # a lamp's glints in a glass sphere, after reflections inside it, are
        # smaller than a pixel: a ray at each pixel's centre finds them or
        # not by a hair (single pixels of 1 against 0 either way, 3% of the
        # rim), so both take the pixel's average: rpict at 4 x, box-filtered
        # down, and icgrid 16 samples a pixel
        # shellcheck disable=SC2086 # the view and the options are lists of words
        rpict $view -x $((4 * n)) -y $((4 * n)) -ps 1 -pj 0 -lw 0 -lr 8 $rad_opts "$out/scene.oct" 2>"$out/rpict.log" |
            pfilt -1 -x "$n" -y "$n" >"$out/rpict.hdr"
        icg_opts=${icg_opts//-pj 0/} # jittered over the pixel
        [[ $icg_opts == *--spp* ]] || icg_opts="$icg_opts --spp 16"
    else
        # shellcheck disable=SC2086
        rpict $view -x "$n" -y "$n" -ps 1 -pj 0 -lw 0 -lr 8 $rad_opts "$out/scene.oct" >"$out/rpict.hdr" \
            2>"$out/rpict.log"
    fi
    # shellcheck disable=SC2086
    "$ICGRID" render $view -x "$n" -y "$n" -lw 0 $icg_opts -q -o "$out/icgrid.exr" "$scene"
    local ic im ir rc rm rr line
    read -r _ ic _ im _ ir < <("$TOOLS/bands" "$out/icgrid.exr")
    read -r _ rc _ rm _ rr < <("$TOOLS/bands" "$out/rpict.hdr")
    line=$(awk -v a="$ic $im $ir" -v b="$rc $rm $rr" -v tol="$tolerance" 'BEGIN {
        split(a, x); split(b, y); bad = 0; s = ""
        for (i = 1; i <= 3; i++) {
            # a band dark in both, below 1% of the brightest band of the sphere
            # (what a backlit glass sphere shows at its centre: faint
            # glints finer than the pixels), or below 1e-6 (light that
            # came through a metre of absorbing solid), is not compared
            dark = (y[1] > y[2] ? (y[1] > y[3] ? y[1] : y[3]) : (y[2] > y[3] ? y[2] : y[3])) * 0.01
            if (dark < 1e-6) dark = 1e-6
            r = y[i] > dark || x[i] > 2 * dark ? (y[i] > 0 ? x[i] / y[i] : 99) : 1
            s = s sprintf(" %.3f", r)
            if (r < 1 - tol || r > 1 + tol) bad = 1
        }
        print s, (bad ? "FAIL" : "ok") }')
    [[ $line == *FAIL ]] && failed=1
    echo "gloss: $label $mat: icgrid / rpict centre, middle, rim$line"
}

