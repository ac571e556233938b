#!/usr/bin/env bash
# timeout: 300
# icgrid's built-in scene generators (src/gen) against Radiance 6.0's
# programs of the same names (pyradiance): for each of genbox, genprism,
# genblinds, gensky, gendaylit, genrev, genworm and gensurf a set of argument
# lists covering every option, several dates, times and places for the
# skies, expressions, function files and data files, run through both;
# build/tools/radcmp compares the scene texts primitive by primitive (names
# and integers equal, reals within 1e-6).  Then bad arguments: exit status 2
# and a message naming the generator.  Prints a table; exits 1 on any
# mismatch.  Skips (exit 0) only when pyradiance is not installed.
# Needs TOOLS (the folder of gen_print and radcmp; default build/tools).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
TOOLS=${TOOLS:-$PWD/build/tools}
# shellcheck source=tests/radiance/env.sh
. tests/radiance/env.sh
if ! radiance_env; then
    echo "test_generators: skipped, pyradiance is not installed"
    exit 0
fi
for t in gen_print radcmp; do
    [[ -x $TOOLS/$t ]] || { echo "test_generators: $TOOLS/$t is missing (make build/tools/$t)" >&2; exit 2; }
done
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-generators.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
printf '0 0\n2 0\n2 1\n1 1.5\n0 1\n' >"$tmp/outline.pts"
printf '0 0  3 0\n3 2\n# the rest is no number\n9 9\n' >"$tmp/partial.pts"
# function files for -f, and gensurf's data files
cat >"$tmp/profile.cal" <<'CAL'
{ a vase: height and radius of t }
vz(t) = 2*t;
vr(t) = .4 + .25*sin(3*PI*t) + .1*t;
segs = 24;
CAL
cat >"$tmp/helix.cal" <<'CAL'
turns = 3;
hx(t) = cos(2*PI*turns*t);
hy(t) = sin(2*PI*turns*t);
CAL
cat >"$tmp/wave.cal" <<'CAL'
amp = .2;
wave(s,t) = amp*sin(2*PI*s)*cos(PI*t);
valid(s,t) = .26 - (s-.5)*(s-.5) - (t-.5)*(t-.5);
CAL
python3 - "$tmp" <<'PY'
import math, sys
d = sys.argv[1]
with open(d + "/height.dat", "w") as f:  # 5 x 4 heights: m = 4, n = 3 with the border
    for j in range(4):
        f.write(" ".join("%.6g" % (math.sin(.7 * i) + math.cos(.4 * j)) for i in range(5)) + "\n")
with open(d + "/centres.dat", "w") as f:  # 4 x 3 heights: m = 4, n = 3 at the cell centres
    for j in range(3):
        f.write(" ".join("%.6g" % (.1 * i * j + .05 * i * i) for i in range(4)) + "\n")
with open(d + "/points.dat", "w") as f:  # 3 x 4 x y z triplets: m = 2, n = 3
    for j in range(4):
        for i in range(3):
            f.write("%.6g %.6g %.6g\n" % (i + .1 * j, 1.5 * j, .2 * i * i - .1 * j))
with open(d + "/short.dat", "w") as f:
    f.write("1 2 3 4 5\n")
with open(d + "/garbled.dat", "w") as f:
    f.write("1 2 x3 4\n")
PY

# one argument list a line: generator and its arguments, quoted as in a
# shell (file names are relative to $tmp, where both programs look for them)
cases=$(cat <<'CASES'
genbox wall_mat end_wall .2 5.2 3.2
genbox m box 1 2 3 -i
genbox m box 1 2 3 -b .1
genbox m box 1 2 3 -i -b .25
genbox m box 1 2 3 -r .1
genbox m box 4 .5 2 -r .2 -n 1
genbox m box 4 .5 2 -r .2 -n 2
genbox m box 1 2 3 -r .1 -n 4
genbox m box 1 1 1 -r .3 -n 16
genbox m box 1 2 3 -i -r .1
genbox m box 1 2 3 -i -r .1 -n 8
genbox m box 1 1 1 -r .1 -s
genprism m pr 3 0 0 1 0 0 1
genprism m pr 4 0 0 2 0 2 1 0 1 -l 0 0 2
genprism m pr 4 0 0 2 0 2 1 0 1 -l .5 .2 -1 -r .1
genprism m pr 5 0 0 2 0 2 1 1 1.5 0 1 -r .2
genprism m pr 5 0 0 2 0 2 1 1 0.5 0 1 -r .1 -l 0 .3 1
genprism m pr 4 0 0 2 0 2 1 0 1 -e
genprism m pr 4 0 0 2 0 2 1 0 1 -c -e
genprism m pr 4 0 0 2 0 2 1 0 1 -c -c -e -e
genprism m pr 4 0 0 0 1 2 1 2 0 -r .1
genprism m pr outline.pts -r .1 -c
genprism m pr outline.pts -l 1 1 3
genprism m pr partial.pts
genblinds m bl 0.1 1 2 5 30
genblinds m bl 0.1 1 2 5 30 -r 0.2
genblinds m bl 0.1 1 2 5 -45 +r 0.3
genblinds m bl 0.05 2 1 20 0 -r .025
genblinds m bl 0.08 1.5 1.2 12 75 +r 1
genblinds m bl 0.08 1.5 1.2 0 10
gensky 3 21 12 -a 37 -o 122 -m 120
gensky 3 21 12
gensky 6 21 10:30PDT -a 40 -o 105
gensky 6 21 12pdt -m 30 -a 38
gensky 12 21 14.25 -a 51.5 -o 0 -m 0 -c
gensky 9 1 +12 -a 35 -o 139 -m 135 -i
gensky 9 1 8 -a 35 -o 139 -m 135 +i -t 4
gensky 4 15 16EST -a 42 -o 71 -u -b 20
gensky 4 15 16EDT -a 42 -o 71 -s -g .3
gensky 7 4 13 -y 2020 -a 45 -o 93 -m 90
gensky 7 4 13 -y 1999 -a -33.9 -o -151.2 -m -150 -R 700 -B 80
gensky 2 29 9:45CET -a 48 -o -11 -y 2024 +s
gensky 1 1 12 -a 64 -o 22 -m 15 -r 0
gensky 11 5 7:10 -a 0 -o 0 -m 0
gensky 8 10 6JST -a 35.7 -o -139.7 -y 2010
gensky 5 1 19 -a 60 -o -10 -m -15 +s -t 6
gensky -ang 45 30 -r 5e6
gensky -ang 89 0
gensky -ang 30 -120 -c -B 100
gensky -ang -3 40 -i
gendaylit 6 21 12 -W 800 100
gendaylit 6 21 12 -W 800 100 -d 15 -i 60
gendaylit 6 21 12 -W 800 100 -C
gendaylit 3 21 9.5 -a 37 -o 122 -m 120 -P 3.2 0.25
gendaylit 3 21 9.5 -a 37 -o 122 -m 120 -P 1.5 0.1 -O 1
gendaylit 12 1 15 -a 52 -o -13 -m -15 -G 200 150 -s
gendaylit 7 15 11 -a 40 -o 74 -m 75 -E 700 -g 0.3
gendaylit 7 15 11 -y 2015 -a 40 -o 74 -m 75 -E 300
gendaylit 9 10 6.2 -a 47 -o -8 -m -15 -W 50 80 -i 60
gendaylit 9 10 5 -W 50 80
gendaylit 1 10 12 -a 60 -o -25 -m -30 -L 0 15000 +c
gendaylit 5 5 14 -W 0 0
gendaylit 5 5 14 -W 1400 50
gendaylit 5 5 14 -W 600 0
gendaylit 4 1 +10 -W 500 120 -s
gendaylit 10 30 16.75 -a 33.9 -o -18.4 -m -30 -L 60000 25000 -O 2 -w
gendaylit -ang 40 20 -L 80000 20000 -O 2
gendaylit -ang 10 -80 -W 300 200 -CIE -C
gendaylit -ang 60 100 -P 8 0.2 -C -l 1 2 3 4 5 6 7
gendaylit -ang 60 100 -P 1 0.01 -w
gendaylit -ang -5 10 -W 0 0 -O 1
gendaylit -ang -3.5 -138 -E 921.3
gendaylit -ang -3 20 -L 0 0 -O 2
gendaylit -ang 30 10 -P 20 0.9
gendaylit -ang 30 10 -L 140000 3000
gendaylit -ang 50 0 -G 500 100 -t 3 -b 20 -R 5
genrev striped torus "sin(2*PI*t)" "2+cos(2*PI*t)" 32 -s
genrev striped torus "sin(2*PI*t)" "2+cos(2*PI*t)" 32
genrev m cyl t 1 4
genrev m pipe "1-t" ".5" 3 -s
genrev m disc 0 "1-t" 5
genrev m disc 0 "1-t" 5 -s
genrev m tub "t*(1-t)" "t" "2*4" -s
genrev m bowl "-cos(PI*t/2)" "sin(PI*t/2)" 12
genrev m spline "bezier(0,1,1,0,t)" "hermite(.2,1,2,0,t)" 10 -e "k = 3" -s
genrev m curve "bspline(0,1,2,3,t)" "k*(1.1-t)" 6 -e "k = .5;"
genrev m vase "vz(t)" "vr(t)" segs -f profile.cal
genrev m vase "vz(t)" "vr(t)" segs -f profile.cal -s
genrev m flat "if(t-.5, 1, t)" "1" 6
genrev m step "if(t-.5, 1, t)" "1+if(t-.5, t-.5, 0)" 6 -s
genworm m w t 0 0 .1 2
genworm m w "cos(t)" "sin(t)" t ".1+t*t" 7
genworm m helix "hx(t)" "hy(t)" "t" ".05" 30 -f helix.cal
genworm m horn "hx(t)" "hy(t)" "2*t" ".02+.2*t" 20 -f helix.cal -e "turns = 1.5"
genworm m w "bspline(0,1,2,3,t)" 0 0 ".1*t" 6
genworm m w "t" "t*t" "0" "r(t)" "n*2" -e "r(t) = .3*(1-t)+.01; n = 5"
genworm m w "sin(2*PI*t)" "cos(2*PI*t)" "t" ".1" 16
genworm m w "2*t" "0" "0" "if(.5-t, .2, .4)" 8
genworm m w "t" "0" "0" ".3-.2*t" 1
gensurf m s s t 0 1 1
gensurf m s s t 0 1 1 -s
gensurf m s s t 0 1 1 -i
gensurf m s "s" "t" "s*s+t*t" 4 3
gensurf m tor "cos(2*PI*s)*(1+.3*cos(2*PI*t))" "sin(2*PI*s)*(1+.3*cos(2*PI*t))" ".3*sin(2*PI*t)" 8 6 -s
gensurf m s "s" "t" "sin(PI*s)*t" 5 4 -s -i
gensurf m s "s" "t" "0" 6 6 -e "valid(s,t)=.3-(s-.5)^2-(t-.5)^2"
gensurf m s "s" "t" "(s-.5)^2" 6 6 -e "valid(s,t)=.3-(s-.5)^2-(t-.5)^2" -s
gensurf m s "s" "t" "wave(s,t)" "2*4" 6 -f wave.cal
gensurf m s "s" "t" "wave(s,t)" 8 6 -f wave.cal -e "amp = .5" -s -i
gensurf m s "s*4" "t*3" height.dat 4 3
gensurf m s "s" "t" height.dat 4 3 -s
gensurf m s "s" "t" centres.dat 4 3
gensurf m s "s" "t" centres.dat 4 3 -s
gensurf m s points.dat points.dat points.dat 2 3
gensurf m s points.dat points.dat points.dat 2 3 -s -i
CASES
)

# bad arguments: expected message fragment | generator and arguments
bad_cases=$(cat <<'CASES'
genbox: needs|genbox m n 1 2
genbox: zsize must be above 0|genbox m n 1 2 0
genbox: xsize must be a finite number|genbox m n nan 2 3
genbox: option -r needs a value|genbox m n 1 2 3 -r
genbox: -b must be above 0|genbox m n 1 2 3 -b -1
genbox: the number of segments|genbox m n 1 2 3 -r .1 -n 1000000000
genbox: unknown option|genbox m n 1 2 3 -q
genbox: -o writes a Wavefront|genbox m n 1 2 3 -o
genbox: the bevel or rounding|genbox m n 1 2 3 -b .6
genprism: not enough vertices|genprism m n 2 0 0 1 1
genprism: 3 points need 6 coordinates|genprism m n 3 0 0 1 0 1
missing.pts: cannot open point file|genprism m n missing.pts
genprism: illegal extrusion vector|genprism m n 3 0 0 1 0 0 1 -l 1 1 0
genprism: rounding greater than height|genprism m n 3 0 0 1 0 0 1 -r 2
genprism: degenerate side|genprism m n 3 0 0 0 0 1 1 -r .1
genprism: points from the standard input|genprism m n -
genprism: coordinate 2 must be a finite number|genprism m n 3 0 x 1 0 0 1
genblinds: needs|genblinds m n .1 1 2 5
genblinds: the ninth argument must be -r or +r|genblinds m n .1 1 2 5 30 -x 2
genblinds: a slat of depth 0.5 cannot bend|genblinds m n .5 1 2 5 30 -r .1
genblinds: the arguments are too large|genblinds m n 90 -1e-9 1e308 14 1
genprism: the arguments are too large|genprism m n 3 1e308 0 1 0 0 1 -l 1e308 0 1
genblinds: nslats must be a whole number|genblinds m n .1 1 2 many 30
gensky: bad month|gensky 13 1 12
gensky: bad day|gensky 3 0 12
gensky: bad time format|gensky 3 21 12:30.5
gensky: unknown time zone|gensky 3 21 12XYZ
gensky: unknown time zone: x|gensky 3 21 12:3x
gensky: unknown option|gensky 3 21 12 -q
gensky: option -a needs a value|gensky 3 21 12 -a
gensky: needs a date|gensky 3 21
gensky: the hour must be from 0 to 24|gensky 3 21 99
gendaylit: bad hour|gendaylit 3 21 24 -W 100 100
gendaylit: needs the sky|gendaylit 3 21 12
gendaylit: wrong output specification|gendaylit 3 21 12 -W 100 100 -O 3
gendaylit: time interval negative|gendaylit 3 21 12 -W 100 100 -i -5
gendaylit: option -W needs a value|gendaylit 3 21 12 -W 100
gendaylit: unknown option|gendaylit 3 21 12 -W 100 100 -z
gendaylit: the altitude must be a finite number|gendaylit -ang inf 0 -P 2 .2
genrev: needs|genrev m n t 1
genrev: unknown option|genrev m n t 1 4 -o
genrev: option -e needs a value|genrev m n t 1 4 -e
genrev: z(t):1: expected|genrev m n "sin(t" 1 4
genrev: undefined function 'foo' called at z(t):1|genrev m n "foo(t)" 1 4
genrev: cannot find function file 'nothere.cal'|genrev m n t 1 4 -f nothere.cal
genrev: -e (argument 7):1: expected|genrev m n t 1 4 -e "a = ;"
genrev: the number of segments '0' is 0|genrev m n t 1 0
genrev: the number of segments|genrev m n t 1 1e9
genrev: evaluating r(t) at t = 0 hit a domain|genrev m n t "sqrt(t-2)" 4
genrev: evaluating z(t) at t = 0 hit|genrev m n "1/t" 1 4
genrev: -s cannot smooth flat.4|genrev m flat "if(t-.5, 1, t)" "1" 6 -s
genrev: evaluating r(t) at t = 0.75|genrev m n t "exp(1000*t)" 4
genworm: needs|genworm m w t 0 0 .1
genworm: unknown option|genworm m w t 0 0 .1 4 -s
genworm: y(t):1: unexpected|genworm m w t "0)" 0 .1 4
genworm: undefined name 'k'|genworm m w t 0 0 k 4
genworm: the number of segments|genworm m w t 0 0 .1 "-3"
genworm: the cone w.c1 joins two points at the same place|genworm m w 0 0 0 t 4
gensurf: needs|gensurf m s s t 0 1
gensurf: -o writes a Wavefront|gensurf m s s t 0 1 1 -o
gensurf: unknown option|gensurf m s s t 0 1 1 -q
gensurf: data from the standard input|gensurf m s s t - 2 2
gensurf: short.dat: bad number of data points|gensurf m s s t short.dat 2 2
gensurf: garbled.dat: garbled data value: x3|gensurf m s s t garbled.dat 1 1
gensurf: z(s,t):1: expected|gensurf m s s t "s+*t" 2 2
gensurf: undefined name 'u'|gensurf m s s t u 2 2
gensurf: m '0' is 0|gensurf m s s t 0 0 2
gensurf: 1000 by 1000 is more than 250000 quadrilaterals|gensurf m s s t 0 1000 1000
gensurf: evaluating x(s,t) at s = 0, t = 0|gensurf m s "log(s-1)" t 0 2 2
xform: not a generator icgrid has built in|xform -t 1 0 0 scene.rad
CASES
)

declare -A total same
gens=(genbox genprism genblinds gensky gendaylit genrev genworm gensurf)
set -f # the argument lists hold '*' in expressions: no file name expansion
for g in "${gens[@]}"; do total[$g]=0 same[$g]=0; done
failed=0
n=0
while read -r gen args; do
    [[ -n $gen ]] || continue
    n=$((n + 1))
    eval "argv=($args)"
    total[$gen]=$((total[$gen] + 1))
    if ! (cd "$tmp" && "$gen" "${argv[@]}") >"$tmp/radiance.rad" 2>"$tmp/radiance.err"; then
        echo "FAIL $gen $args: Radiance's $gen failed: $(head -c 300 "$tmp/radiance.err")"
        failed=1
        continue
    fi
    if ! "$TOOLS/gen_print" --dir "$tmp" "$gen" "${argv[@]}" >"$tmp/icgrid.rad" 2>"$tmp/icgrid.err"; then
        echo "FAIL $gen $args: icgrid's failed: $(cat "$tmp/icgrid.err")"
        failed=1
        continue
    fi
    if diff_line=$("$TOOLS/radcmp" "$tmp/radiance.rad" "$tmp/icgrid.rad"); then
        [[ -n ${IDENTICAL_LOG:-} ]] && { cmp -s "$tmp/radiance.rad" "$tmp/icgrid.rad" && echo "identical $gen $args" || echo "within $gen $args"; } >>"$IDENTICAL_LOG"
        same[$gen]=$((same[$gen] + 1))
        [[ ${VERBOSE:-0} == 1 ]] && echo "ok   $gen $args ($diff_line)"
    else
        echo "FAIL $gen $args: $diff_line (Radiance's first, icgrid's second)"
        failed=1
    fi
done <<<"$cases"

declare -A bad_total bad_ok
for g in "${gens[@]}" xform; do bad_total[$g]=0 bad_ok[$g]=0; done
while IFS='|' read -r want cmd; do
    [[ -n $cmd ]] || continue
    eval "argv=($cmd)"
    g=${argv[0]}
    bad_total[$g]=$((bad_total[$g] + 1))
    status=0
    "$TOOLS/gen_print" --dir "$tmp" "${argv[@]}" >"$tmp/out" 2>"$tmp/err" || status=$?
    if [[ $status -ne 2 ]]; then
        echo "FAIL bad arguments '$cmd': exit status $status, expected 2"
        failed=1
    elif [[ -s $tmp/out ]]; then
        echo "FAIL bad arguments '$cmd': printed scene text"
        failed=1
    elif ! grep -qF -- "$want" "$tmp/err"; then
        echo "FAIL bad arguments '$cmd': message '$(cat "$tmp/err")' lacks '$want'"
        failed=1
    else
        bad_ok[$g]=$((bad_ok[$g] + 1))
    fi
done <<<"$bad_cases"

printf '%-10s %8s %8s %10s %8s\n' generator cases "same" "bad args" "exit 2"
for g in "${gens[@]}" xform; do
    printf '%-10s %8s %8s %10s %8s\n' "$g" "${total[$g]:-0}" "${same[$g]:-0}" "${bad_total[$g]}" "${bad_ok[$g]}"
done
if [[ $failed -ne 0 ]]; then
    echo "test_generators: FAILED"
    exit 1
fi
echo "test_generators: all $n argument lists give Radiance's primitives; every bad list exits 2 with a message"
