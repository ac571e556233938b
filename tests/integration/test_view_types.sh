#!/usr/bin/env bash
# Radiance's view types against Radiance 6.0 itself (pyradiance's vwrays,
# rpict). (1) For every type (-vtv -vtl -vtc -vth -vta -vts) and several
# views (odd aspect, -vs/-vl shifts, -vo/-va clipping, -vf files) the ray of
# every pixel (origin, direction, which pixels have none) equals vwrays',
# at the default pixel aspect and with -pa 0 (build/tools/viewrays). (2) The
# image size of a render equals rpict's for each type. (3) Renders of a scene
# of glows only (no lighting, so each pixel's value is exact): icgrid's
# pixels equal rpict's (-ps 1 -pj 0), so fisheye corners are black, -vo
# clips what is near and -va blacks out what is far. (0) The command line:
# options and view file lines apply in order, as in rpict.
# Without pyradiance only the command-line checks (0) run.
set -euo pipefail
cd "$(dirname "$0")/../.."
: "${ICGRID:?set ICGRID to bin/icgrid}" "${TOOLS:?set TOOLS to the tools folder (build/tools)}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0
fail=0
# shellcheck source=tests/integration/check.sh
. tests/integration/check.sh

# (0) the command line, without Radiance: options apply in order, a view
# file's lines too (rpict -vf), --frame takes one line; bad views say why
printf 'void glow g 0 0 4 1 1 1 0\ng sphere s 0 0 4 0 5 0 1\n' > "$tmp/s.rad"
printf -- '-vtv -vh 40 -vv 40\nrpict -x 10 -vtv -vh 60 -vv 30 s.oct\n' > "$tmp/path.vf"
size_of() { awk -F'[:,]' '/"width"/ {w = $2 + 0} /"height"/ {h = $2 + 0} END {print w "x" h}' "$tmp/st.json"; }
expect_size() {
    local what=$1 want=$2
    shift 2
    check "$what" 0 "" "$ICGRID" render "$@" -x 64 -y 64 -q -o "$tmp/o.hdr" --stats "$tmp/st.json" "$tmp/s.rad"
    if [[ $(size_of) != "$want" ]]; then
        echo "FAIL $what: $(size_of), expected $want"
        fail=$((fail + 1))
    fi
}
expect_size "-vf applies every line in order" 64x30 -vf "$tmp/path.vf"
expect_size "--frame 0 takes the first line alone" 64x64 -vf "$tmp/path.vf" --frame 0
expect_size "options after -vf override it" 64x15 -vf "$tmp/path.vf" -vv 30 -vh 60 -vv 15
expect_size "-vf overrides options before it" 64x30 -vh 10 -vf "$tmp/path.vf"
expect_size "an angular fisheye is as wide as its angles" 64x32 -vta -vh 180 -vv 90
check "a camera path without --frame is noted" 0 "has 2 view lines: all applied in order" \
    "$ICGRID" render -vf "$tmp/path.vf" -x 8 -y 8 -o "$tmp/o.hdr" "$tmp/s.rad"
check "an unknown view type" 2 "-vt: unknown view type 'q'; Radiance's are v l c h a s" \
    "$ICGRID" render -vtq -o "$tmp/o.hdr" "$tmp/s.rad"
check "no -vtp in Radiance 6.0" 2 "unknown view type 'p'" "$ICGRID" render -vtp -o "$tmp/o.hdr" "$tmp/s.rad"
check "a fisheye wider than 360 degrees" 2 "-vh 400 must be at most 360 degrees" \
    "$ICGRID" render -vta -vh 400 -o "$tmp/o.hdr" "$tmp/s.rad"
check "-va before -vo" 2 "clipping distances -vo 2 -va 1" "$ICGRID" render -vo 2 -va 1 -o "$tmp/o.hdr" "$tmp/s.rad"
echo "-vtx" > "$tmp/bad.vf"
check "a bad view file line" 2 "bad.vf:1: -vt: unknown view type 'x'" \
    "$ICGRID" render -vf "$tmp/bad.vf" -o "$tmp/o.hdr" "$tmp/s.rad"
[[ $fail -eq 0 ]] || failed=1

# shellcheck source=tests/radiance/env.sh
. tests/radiance/env.sh
if ! radiance_env 2>/dev/null; then
    echo "test_view_types: skipped the comparisons with Radiance: pyradiance is not installed"
    [[ $failed -eq 0 ]] || echo "test_view_types: FAILED"
    exit "$failed"
fi

# (1) rays, view by view: "options | -x -y"
printf 'rview -vtv -vp 1 2 3 -vd 0 1 0 -vh 40\nVIEW= -vta -vh 200 -vv 190 -vs 0.1\n' > "$tmp/two.vf"
views=(
    "-vtv -vp 1 2 3 -vd 0.3 1 -0.2 -vu 0 0 1 -vh 60 -vv 40|37 23"
    "-vtv -vp 0 0 0 -vd 1 1 1 -vh 20 -vv 70 -vs 0.25 -vl -0.4|31 40"
    "-vtv -vp -1 4 2 -vd 0 -1 0 -vh 50 -vv 50 -vo 0.7 -va 6|24 24"
    "-vtl -vp -4 2.5 2.5 -vd 0 0 -1 -vu -1 0 0 -vh 5 -vv 5|20 20"
    "-vtl -vp 1 1 1 -vd 1 0 -1 -vh 3 -vv 1.5 -vs 0.5 -vl 0.1 -vo 0.2 -va 4|33 17"
    "-vtc -vp -5 2.5 .5 -vd 1 0 0 -vh 360 -vv 65|64 48"
    "-vtc -vp 0 0 0 -vd 0 1 0.2 -vh 180 -vv 90 -vs -0.2 -vl 0.3 -vo 0.5 -va 9|29 31"
    "-vth -vp 0 0 1 -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180|33 33"
    "-vth -vp 2 2 2 -vd -1 0 0 -vh 150 -vv 120 -vs 0.3 -vo 0.25 -va 2|30 27"
    "-vta -vp -5.56568 2.72228 2.43935 -vd 0.9112 0.160669 -0.34161 -vh 180 -vv 175|40 40"
    "-vta -vp 0 0 0 -vd 0 1 0 -vh 180 -vv 180 -vo 0.56|32 32"
    "-vta -vp 0 0 0 -vd 0 0 -1 -vu 0 1 0 -vh 360 -vv 360 -vl 0.2 -va 3|35 29"
    "-vts -vp 0 0 0 -vd 0 1 0 -vh 200 -vv 150 -vs 0.2 -vl -0.1|41 37"
    "-vts -vp 1 0 0 -vd 1 1 0 -vh 300 -vv 300 -vo 0.1 -va 0.9|25 25"
    "-vf $tmp/two.vf|30 30"
    "-vf $tmp/two.vf -vtv -vh 40 -vv 30 -vo 1|30 30"
)
for c in "${views[@]}"; do
    IFS='|' read -r opts size <<<"$c"
    read -r x y <<<"$size"
    for pa in 1 0; do
        # shellcheck disable=SC2086  # a list of options
        vwrays -ff $opts -x "$x" -y "$y" -pa "$pa" > "$tmp/vwrays.ff"
        # shellcheck disable=SC2086
        if ! out=$("$TOOLS/viewrays" --compare "$tmp/vwrays.ff" $opts -x "$x" -y "$y" -pa "$pa" 2>&1); then
            echo "FAIL rays of $opts -x $x -y $y -pa $pa:"
            while IFS= read -r line; do echo "  | $line"; done <<<"$out"
            failed=1
        fi
        # shellcheck disable=SC2086
        theirs=$(vwrays -d $opts -x "$x" -y "$y" -pa "$pa" | awk '{print $1, $2, $3, $4}')
        # shellcheck disable=SC2086
        ours=$("$TOOLS/viewrays" -d $opts -x "$x" -y "$y" -pa "$pa")
        if [[ $ours != "$theirs" ]]; then
            echo "FAIL size of $opts -x $x -y $y -pa $pa: viewrays $ours, vwrays $theirs"
            failed=1
        fi
    done
done
echo "test_view_types: rays of ${#views[@]} views x 2 pixel aspects compared with vwrays"

# (2) and (3): a red glow sphere in front of a green one, under a blue sky
cat > "$tmp/glows.rad" <<'EOF'
void glow blue 0 0 4 0 0 1 0
blue source sky 0 0 4 0 0 1 360
void glow red 0 0 4 1 0 0 0
red sphere near 0 0 4 0 2 0 0.5
void glow green 0 0 4 0 1 0 0
green sphere far 0 0 4 0 6 0 2.5
EOF
# the same behind a pane of glass: what goes through it keeps the rest of
# the distance to the aft plane (Radiance's rmax), its reflection has none
{
    cat "$tmp/glows.rad"
    echo "void glass pane 0 0 3 0.8 0.8 0.8"
    echo "pane polygon p 0 0 12 -3 1 -3 3 1 -3 3 1 3 -3 1 3"
} > "$tmp/glass.rad"
oconv "$tmp/glows.rad" > "$tmp/glows.oct"
oconv "$tmp/glass.rad" > "$tmp/glass.oct"
renders=(
    "glows|-vta -vh 360 -vv 360|40 30"
    "glows|-vta -vd 0 1 0.3 -vh 180 -vv 120 -vs 0.1|40 30"
    "glows|-vth -vh 180 -vv 180|33 33"
    "glows|-vtc -vh 360 -vv 90|64 24"
    "glows|-vtl -vh 4 -vv 3|40 40"
    "glows|-vts -vh 250 -vv 200|40 40"
    "glows|-vtv -vh 60 -vv 45 -vo 3|40 40"
    "glows|-vtv -vh 60 -vv 45 -va 4|40 40"
    "glows|-vta -vh 360 -vv 360 -vo 3 -va 5|36 36"
    "glass|-vtv -vh 60 -vv 45 -va 4|40 40"
    "glass|-vta -vh 360 -vv 360 -va 4|36 36"
    "glass|-vtv -vh 60 -vv 45 -vo 1.5 -va 4|40 40"
)
for c in "${renders[@]}"; do
    IFS='|' read -r scene opts size <<<"$c"
    read -r x y <<<"$size"
    # shellcheck disable=SC2086
    rpict $opts -x "$x" -y "$y" -ps 1 -pj 0 -ab 0 -w "$tmp/$scene.oct" > "$tmp/r.hdr"
    # shellcheck disable=SC2086
    "$ICGRID" render $opts -x "$x" -y "$y" -pj 0 -q -o "$tmp/i.hdr" --stats "$tmp/i.json" "$tmp/$scene.rad"
    theirs=$(getinfo -d < "$tmp/r.hdr" | awk '{print $4 "x" $2}')
    ours=$(awk -F'[:,]' '/"width"/ {w = $2 + 0} /"height"/ {h = $2 + 0} END {print w "x" h}' "$tmp/i.json")
    if [[ $ours != "$theirs" ]]; then
        echo "FAIL image size of $opts -x $x -y $y: icgrid $ours, rpict $theirs"
        failed=1
        continue
    fi
    # pixels whose colour differs (edges may fall either way: at most 2%),
    # and black ones: none where rpict is black may be lit, and vice versa
    verdict=$(paste <(pvalue -h -H -d "$tmp/r.hdr") <(pvalue -h -H -d "$tmp/i.hdr") | awk '
        { d = 0; for (i = 1; i <= 3; i++) { x = $i - $(i + 3); if (x < 0) x = -x; if (x > d) d = x }
          if (d > 0.01) n++
          rb = $1 + $2 + $3 == 0; ib = $4 + $5 + $6 == 0; black += rb; if (rb != ib) bad++ }
        END { printf "%d %d %d %d\n", n, NR, black, bad }')
    read -r differ pixels black bad <<<"$verdict"
    if ((differ * 50 > pixels || bad * 50 > pixels)); then
        echo "FAIL render of $scene $opts: $differ of $pixels pixels differ from rpict's, $bad differ in being black"
        failed=1
    else
        echo "test_view_types: render $scene $opts ($ours): $differ of $pixels pixels differ from rpict's, $black black"
    fi
done
if [[ $failed -ne 0 ]]; then
    echo "test_view_types: FAILED"
    exit 1
fi
echo "test_view_types: ok"
