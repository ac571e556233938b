#!/usr/bin/env bash
# timeout: 60
# src/cal against Radiance 6.0 (pyradiance), expression by expression, within
# 1e-9 relative. Pure calcomp (arithmetic, precedence, rand, select, the
# library) through rcalc -od; the renderer's functions (noise3, its partial
# derivatives, fnoise3, erf, erfc) and rayinit.cal's through rtrace: each
# value is the x perturbation of a texfunc on a plane facing +z, read back
# from the perturbed normal (-on, doubles) as Nx/Nz, so it keeps double
# precision. icgrid's values come from build/tools/caleval. Prints the table.
# Domain errors are not compared: src/cal gives 0 (as calcomp's source
# intends), the 6.0 binaries give NaN or inf.
set -euo pipefail
cd "$(dirname "$0")/../.."

# shellcheck source=tests/radiance/env.sh
. tests/radiance/env.sh
radiance_env
caleval=${TOOLS:-build/tools}/caleval
[[ -x $caleval ]] || { echo "test_cal_radiance: $caleval is not built (make ${TOOLS:-build/tools}/caleval)" >&2; exit 2; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-cal.XXXXXX")
if [[ -n ${KEEP:-} ]]; then echo "keeping $tmp"; else trap 'rm -rf "$tmp"' EXIT; fi
failed=0

pure=(
    '2^3^2' '-2^2' '2^-1' '1-2-3' '8/2/2' '2*3+4*5' '(1+2)*3' '-(3-5)*2' '.5+1e-3' '3/7' '10/3*3'
    'rand(.3)' 'rand(12.7)' 'rand(-4.25)' 'rand(1e6)' 'select(0,5,6,7)' 'select(2,5,6,7)' 'select(3.4,5,6,7)'
    'max(1,5,3)' 'min(4,-2,8)' 'if(0,1,2)' 'if(.1,1,2)' 'sqrt(2)' 'sin(1.2)' 'cos(1.2)' 'tan(1.2)'
    'asin(.3)' 'acos(.3)' 'atan(3)' 'atan2(1,-2)' 'floor(-2.5)' 'ceil(-2.5)' 'exp(1.5)' 'log(7)'
    'log10(7)' '2^.5^2'
)
ray=(
    'noise3(.3,1.7,-2.2)' 'noise3x(.3,1.7,-2.2)' 'noise3y(.3,1.7,-2.2)' 'noise3z(.3,1.7,-2.2)'
    'noise3(-12.25,3.5,0.125)' 'noise3(-2,-3,-4)' 'noise3(100.1,-200.7,33.3)' 'noise3x(-5.5,2.25,7.75)'
    'fnoise3(.3,1.7,-2.2)' 'fnoise3(-12.25,3.5,0.125)' 'fnoise3(100.1,-200.7,33.3)' 'fnoise3(-.0001,0,.9999)'
    'erf(.3)' 'erf(-1.7)' 'erfc(.3)' 'erfc(2.5)' 'rand(.3)'
    'turbulence(1.1,2.2,3.3,.02)' 'turbulencex(1.1,2.2,3.3,.02)' 'turbulencez(-4,5.5,.7,.01)'
    'nrand(.4)' 'unif2norm(.9)' 'noise3d(2,.3,1.7,-2.2)' 'noise3b(.5,.6,.7)'
    'bezier(1,2,-3,4,.3)' 'hermite(1,2,-3,4,.3)' 'bspline(1,2,-3,4,.3)' 'fade(2,5,3)' 'tri(7.3,2)'
    'mod(-7.5,2)' 'sgn(-3)' 'abs(-3.5)' 'Acos(1.5)' 'Asin(-.4)' 'Atan2(0,0)' 'Exp(-200)' 'Sqrt(-4)'
    'clip(1.5)' 'grey(.2,.5,.9)' 'linterp(.25,2,6)' 'inside(0,.5,1)' 'xor(1,-1)' 'PI*DEGREE'
    'dot(D,N)' 'cross(2,D,P)' 'Px-3' '1-.35*(1+fnoise3(3*Px,3*Py,3*Pz))' 'noise3(Px/3,.2,.1)'
)

rows=()
compare() { # expr icgrid radiance
    local verdict
    verdict=$(awk -v a="$2" -v b="$3" 'BEGIN {
        d = a - b; if (d < 0) d = -d; m = (a < 0 ? -a : a); n = (b < 0 ? -b : b); if (n > m) m = n;
        r = (m > 0 ? d / m : 0); printf "%.2g %s", r, (r <= 1e-9 ? "ok" : "DIFFERS") }')
    rows+=("$(printf '%-38s %24s %24s  %s' "$1" "$2" "$3" "$verdict")")
    [[ $verdict == *ok ]] || failed=$((failed + 1))
}

for e in "${pure[@]}"; do
    ours=$("$caleval" -- "$e" 2>/dev/null || true)
    theirs=$(rcalc -n -od -e "\$1=$e" 2>/dev/null | od -v -An -t f8 | awk '{printf "%.17g", $1}')
    [[ -n $ours ]] || ours=error
    [[ -n $theirs ]] || theirs=error
    compare "$e" "$ours" "$theirs"
done

# One rtrace run: ray i hits the plane at Px = i, where tdx is expression i.
{
    printf 'tdx = select(floor(Px+.5)+1'
    for e in "${ray[@]}"; do printf ',\n\t%s' "$e"; done
    printf ');\n'
} >"$tmp/ref.cal"
cat >"$tmp/scene.rad" <<'EOF'
void texfunc tf
4 tdx 0 0 ref.cal
0
0
tf plastic m
0
0
5 .5 .5 .5 0 0
m polygon p
0
0
12 -1 -1 0  1000 -1 0  1000 1 0  -1 1 0
EOF
(cd "$tmp" && oconv scene.rad >scene.oct)
n=${#ray[@]}
for ((i = 0; i < n; i++)); do echo "$i 0 1 0 0 -1"; done >"$tmp/rays"
(cd "$tmp" && rtrace -h -w -ovn -fad scene.oct <rays | od -v -An -t f8 -w48 |
    awk '{printf "%.17g\n", $4 / $6}') >"$tmp/theirs"
mapfile -t theirs <"$tmp/theirs"
for ((i = 0; i < n; i++)); do
    e=${ray[$i]}
    # the ray's names as rtrace sees them: D = (0,0,-1), N = (0,0,1), P = (i,0,0)
    ours=$("$caleval" -c 3=-1 -c 6=1 -c 7="$i" -r -- "$e" 2>/dev/null || true)
    [[ -n $ours ]] || ours=error
    compare "$e" "$ours" "${theirs[$i]:-missing}"
done

# icgrid's own library (src/cal/library.c, used where RAYPATH has no
# rayinit.cal) against Radiance's rayinit.cal, name by name, on one ray
lib=(
    'A1' 'AC' 'PI' 'DEGREE' 'bound(0,1.7,1)' 'Acos(1.3)' 'Asin(-2)' 'Atan2(0,0)' 'Atan2(1,-3)' 'Exp(-200)' 'Sqrt(-1)'
    'and(1,-1)' 'or(-1,2)' 'not(.5)' 'xor(1,1)' 'abs(-3)' 'sgn(-.2)' 'sq(3)' 'inside(0,.5,1)' 'frac(-2.25)'
    'mod(-7,3)' 'tri(5.5,2)' 'linterp(.3,2,4)' 'noop(5)' 'clip(1.5)' 'noneg(-1)' 'grey(.2,.5,.9)'
    'clipgrey(2,2,2)' 'dot(D,N)' 'cross(2,D,P)' 'fade(1,3,2)' 'hermite(1,2,.5,-.5,.3)' 'bezier(1,2,4,3,.6)'
    'bspline(1,2,4,3,.6)' 'turbulence(.3,.7,.2,.1)' 'turbulencey(.3,.7,.2,.1)' 'unif2norm(.2)' 'unif2norm(.9)'
    'nrand(3)' 'U' 'V' 'noise3d(2,.1,.2,.3)' 'select(3,D(1),D(2),D(3))'
)
for e in "${lib[@]}"; do
    args=(-c 1=.3 -c 2=.4 -c 3=-.866 -c 4=0 -c 5=.6 -c 6=.8 -c 7=1.5 -c 8=-2 -c 9=.25 -a 4,5,6 -r -- "$e")
    radiance_lib=$("$caleval" "${args[@]}" 2>/dev/null || echo error)
    own_lib=$(RAYPATH=/nonexistent "$caleval" "${args[@]}" 2>/dev/null || echo error)
    compare "library $e" "$own_lib" "$radiance_lib"
done

printf '%-38s %24s %24s  %s\n' expression icgrid radiance 'relative difference'
printf '%s\n' "${rows[@]}"
if ((failed)); then
    echo "test_cal_radiance: $failed of ${#rows[@]} values differ from Radiance's" >&2
    exit 1
fi
echo "test_cal_radiance: all ${#rows[@]} values agree with Radiance's within 1e-9"
