# scripts/radiance/suite-standins.sh: the copy of the suite that
# scripts/radiance-suite.sh renders in, with stand-ins for two inputs it
# lacks: sunset.hdr and Radiance's font helvet.fnt. Scenes that need the
# other missing files (vase.rtm, blinds20c.xml) are "missing input" rows.
# Sourced by scripts/radiance-suite.sh.
# shellcheck shell=bash disable=SC2154  # the settings of suite-options.sh

# $work/suite: a fresh copy of the suite (its reference results, ref/, left
# out) with the stand-ins; what a run before left in a kept --work goes first
copy_suite() {
    rm -rf "$work/suite" "$work/plan" "$work/oct" "$work/cases" "$work/rows.tsv"
    cp -r "$suite" "$work/suite"
    rm -rf "$work/suite/ref"
    make_sky "$work"
    [[ -e $work/suite/helvet.fnt ]] || make_font "$work/suite"
}

# The stand-in for sunset.hdr (a photograph of the sunset of Nov. 6 2018 in
# Berkeley): gensky's clear sky without sun for that day at 17:00 PST (the
# sun at 0.1 degrees, where sunset_sky.rad puts its own sun), seen as
# fisheye.cal reads it: an angular fisheye of 180 degrees looking west (-x),
# up +z, so that north (+y) is to the right, as colorpict's -rz 90 turns it.
# sunset_sky.rad multiplies the picture by 37, so its values are gensky's
# radiance over 37.
make_sky() {
    local dir=$1
    {
        gensky 11 6 17:00PST -s -a 37.87 -o 122.27 -m 120 -y 2018
        printf '%s\n' "skyfunc glow sky_glow 0 0 4 1 1 1 0" "sky_glow source sky 0 0 4 0 0 1 180" \
            "sky_glow source ground 0 0 4 0 0 -1 180"
    } >"$dir/standin-sky.rad"
    oconv "$dir/standin-sky.rad" >"$dir/standin-sky.oct"
    rpict -vta -vp 0 0 0 -vd -1 0 0 -vu 0 0 1 -vh 180 -vv 180 -x 256 -y 256 -ab 0 "$dir/standin-sky.oct" 2>/dev/null |
        pcomb -s "$(awk 'BEGIN { printf "%.9g", 1 / 37 }')" - >"$dir/suite/sunset.hdr"
}

# The stand-in for helvet.fnt, Radiance's library font, which pyradiance
# lacks (patterns.mat and ballcompare.rad write text with it): every printable
# character a block of the font's 256 x 256 cell (Radiance's font format:
# character code, vertex count, then x y of each vertex, 0 to 255).
make_font() {
    awk 'BEGIN { print 32, 0; for (c = 33; c <= 126; c++) print c, 4, 40, 0, 216, 0, 216, 200, 40, 200 }' \
        >"$1/helvet.fnt"
}
