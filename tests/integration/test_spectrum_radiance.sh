#!/usr/bin/env bash
# timeout: 120
# Radiance 6's spectral patterns (spectrum, specfile, specfunc, specdata,
# specpict) against Radiance 6.0 (pyradiance): each case is a glow of
# radiance 1 1 1 modified by the pattern, seen straight down by rays from
# z = 1 (rtrace -h -ab 0); icgrid's radiance along the same rays comes from
# build/tools/rayvalue (the same pattern chain the renderer evaluates). The
# colours must agree within 2e-3 of the colour's largest channel (Radiance's
# CIE tables are quantised to 1/65535 and icgrid integrates the CIE's own
# 1 nm table). specfunc jitters its samples in Radiance, not in icgrid: its
# rtrace value is the mean of 20000 rays and its functions are smooth and in
# gamut (the mean of clipped colours is not the clip of the mean). Prints a
# table and the worst difference of each type. Skips (exit 0) only when
# pyradiance is not installed.
set -euo pipefail
cd "$(dirname "$0")/../.."

# shellcheck source=tests/radiance/env.sh
. tests/radiance/env.sh
radiance_or_skip test_spectrum_radiance
rayvalue=$(radiance_tool test_spectrum_radiance rayvalue) || exit 2
radiance_workdir spectrum
tolerance=2e-3
failed=0
rows=()
declare -A worst=()

# ---- files the cases read ----
# a smooth spectrum of n values over a..b (awk)
values() { awk -v n="$1" 'BEGIN { for (i = 0; i < n; i++) { x = i / (n - 1); printf " %.6g", 0.35 + 0.4 * x + 0.2 * sin(7 * x) } }'; }
{ echo "# 41 points, 380..780"; echo 1; echo "380 780 41"; values 41; echo; } >rising.dat
{ echo "# 9 points, 720..420 (falling)"; echo 1; echo "720 420 9"; values 9; echo; } >falling.dat
{ echo "# 31 points over 300..900"; echo 1; echo "300 900 31"; values 31; echo; } >wide.dat
# specdata: position (0..1, 3 points) by wavelength (400..700, 16 points)
{ echo 2; echo "0 1 3"; echo "400 700 16"; values 16; echo; values 16 | awk '{for (i = NF; i > 0; i--) printf " %s", $i; print ""}'; values 16 | awk '{for (i = 1; i <= NF; i++) printf " %.6g", 1.2 - $i; print ""}'; } >pos_wl.dat
cat >spec.cal <<'EOF'
{ smooth functions of wavelength w, with the pattern's real arguments }
wave(w) = arg(3) + arg(4) * sin((w - 380) / arg(5));
ramp(w) = .3 + .5 * (w - 380) / 400;
{ specdata, specpict: a function of (value, wavelength) }
tilt(v, w) = v * (1 + (w - 580) / 800);
EOF
# a hyperspectral picture: 4 x 3 pixels of 6 bands over 760..400 nm
python3 - <<'EOF'
import math
nc, w, h = 6, 4, 3
with open("test.hsr", "wb") as f:
    f.write(b"#?RADIANCE\nNCOMP=6\nWAVELENGTH_SPLITS= 760 600 500 400\nFORMAT=Radiance_spectra\n\n")
    f.write(b"-Y %d +X %d\n" % (h, w))
    for y in range(h):
        for x in range(w):
            v = [0.2 + 0.6 * (0.5 + 0.5 * math.sin(1.3 * x + 0.7 * y + 0.9 * k)) for k in range(nc)]
            e = math.frexp(max(v))[1]  # max(v) = m 2^e, m in [0.5, 1)
            f.write(bytes(int(c / 2.0 ** e * 256) for c in v) + bytes([e + 128]))
EOF

# ---- case TYPE NAME RAYS_PER_POINT "POINTS x,y ..." PATTERN-TEXT ----
case_() {
    local type=$1 name=$2 repeat=$3 points=$4 pattern=$5
    cat >"$name.rad" <<EOF
$pattern
s glow g
0
0
4 1 1 1 0
g polygon p
0
0
12 -1 -1 0  2 -1 0  2 2 0  -1 2 0
EOF
    : >"$name.rays"
    : >"$name.one"
    local pt x y
    for pt in $points; do
        x=${pt%,*} y=${pt#*,}
        echo "$x $y 1 0 0 -1" >>"$name.one"
        for ((i = 0; i < repeat; i++)); do echo "$x $y 1 0 0 -1"; done >>"$name.rays"
    done
    oconv "$name.rad" >"$name.oct"
    rtrace -h -ab 0 "$name.oct" <"$name.rays" 2>"$name.err" |
        awk -v r="$repeat" '{ s1 += $1; s2 += $2; s3 += $3 } NR % r == 0 { printf "%.9g %.9g %.9g\n", s1 / r, s2 / r, s3 / r; s1 = s2 = s3 = 0 }' >"$name.theirs"
    if ! "$rayvalue" "$name.rad" <"$name.one" >"$name.ours" 2>"$name.ourerr"; then
        rows+=("$(printf '%-9s %-22s icgrid failed: %s' "$type" "$name" "$(head -c 200 "$name.ourerr")")")
        failed=$((failed + 1))
        return
    fi
    local line
    while read -r line; do
        rows+=("$(printf '%-9s %-22s %s' "$type" "$name" "$line")")
        [[ $line == *DIFFERS* ]] && failed=$((failed + 1))
        local d=${line##* rel }
        d=${d%% *}
        if [[ -z ${worst[$type]:-} ]] || awk -v a="$d" -v b="${worst[$type]}" 'BEGIN { exit !(a > b) }'; then
            worst[$type]=$d
        fi
    done < <(paste -d' ' "$name.ours" "$name.theirs" | awk -v t="$tolerance" '{
        m = 0; d = 0
        for (k = 1; k <= 3; k++) { b = $(k + 3); if (b < 0) b = -b; if (b > m) m = b }
        for (k = 1; k <= 3; k++) { e = $k - $(k + 3); if (e < 0) e = -e; if (e > d) d = e }
        r = (m > 0 ? d / m : d)
        printf "icgrid %.5f %.5f %.5f  rtrace %.5f %.5f %.5f  rel %.2e %s\n", $1, $2, $3, $4, $5, $6, r,
            (NF == 6 && r <= t ? "ok" : "DIFFERS") }')
}

one="0.5,0.5"
# spectrum: few and many values, rising and falling, narrower and wider than 380..780
case_ spectrum three_values 1 "$one" "void spectrum s 0 0 5 400 700 .2 .8 .5"
case_ spectrum four_values 1 "$one" "void spectrum s 0 0 6 400 700 .2 .8 .5 .3"
case_ spectrum six_falling 1 "$one" "void spectrum s 0 0 8 700 420 .2 .8 .5 .3 .9 .4"
case_ spectrum many_rising 1 "$one" "void spectrum s 0 0 83 380 780$(values 81)"
case_ spectrum many_falling 1 "$one" "void spectrum s 0 0 42 780 380$(values 40)"
case_ spectrum narrow_rising 1 "$one" "void spectrum s 0 0 7 500 560 .4 .7 .9 .6 .5"
case_ spectrum narrow_falling 1 "$one" "void spectrum s 0 0 7 610 540 .4 .7 .9 .6 .5"
case_ spectrum band_10nm 1 "$one" "void spectrum s 0 0 5 525 535 1 1 1"
case_ spectrum wide_rising 1 "$one" "void spectrum s 0 0 15 300 900$(values 13)"
case_ spectrum wide_falling 1 "$one" "void spectrum s 0 0 15 900 300$(values 13)"
case_ spectrum equal_energy 1 "$one" "void spectrum s 0 0 43 380 780$(printf ' 1%.0s' {1..41})"
# specfile
case_ specfile rising_41 1 "$one" "void specfile s 1 rising.dat 0 0"
case_ specfile falling_9 1 "$one" "void specfile s 1 falling.dat 0 0"
case_ specfile wide_31 1 "$one" "void specfile s 1 wide.dat 0 0"
# specfunc: a .cal function with arguments; ranges full, narrower, wider, reversed
case_ specfunc full 20000 "$one" "void specfunc s 2 wave spec.cal 0 5 380 780 .6 .25 60"
case_ specfunc narrow 20000 "$one" "void specfunc s 2 wave spec.cal 0 5 450 650 .6 .25 40"
case_ specfunc wide 20000 "$one" "void specfunc s 2 wave spec.cal 0 5 300 900 .6 .25 80"
case_ specfunc reversed 20000 "$one" "void specfunc s 2 ramp spec.cal 0 2 780 380"
case_ specfunc transformed 20000 "$one" "void specfunc s 8 wave spec.cal -s 2 -t 1 0 0 0 5 420 720 .5 .2 50"
# specdata: position and wavelength, at several positions (one beyond the grid)
case_ specdata position 1 "0.1,0.5 0.5,0.5 0.8,0.5 1.3,0.5" "void specdata s 4 tilt pos_wl.dat spec.cal Px 0 0"
case_ specdata noop 1 "0.3,0.5 0.6,0.5" "void specdata s 4 noop pos_wl.dat . Px 0 0"
# specpict: a 4 x 3 hyperspectral picture, between pixels and at its corners
case_ specpict tilt 1 "0.1,0.1 0.5,0.4 1.2,0.9 0.9,0.2" "void specpict s 5 tilt test.hsr spec.cal Px Py 0 0"
case_ specpict clip 1 "0.3,0.6 1.0,0.5" "void specpict s 5 clip test.hsr . Px Py 0 0"

printf '%-9s %-22s %s\n' type case 'colours and the relative difference (of the largest channel)'
printf '%s\n' "${rows[@]}"
for t in spectrum specfile specfunc specdata specpict; do
    echo "test_spectrum_radiance: worst $t ${worst[$t]:-none}"
done
if ((failed)); then
    echo "test_spectrum_radiance: $failed colours differ from rtrace's by more than $tolerance" >&2
    exit 1
fi
echo "test_spectrum_radiance: all ${#rows[@]} colours agree with rtrace's within $tolerance"
