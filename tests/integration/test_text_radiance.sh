#!/usr/bin/env bash
# timeout: 120
# Text patterns (src/pattern/text.c) against Radiance 6.0 (pyradiance): for
# each case, build/tools/textmask prints where the text is foreground over a
# grid of points on the plane z = 0, and rtrace shoots the same points
# (straight down, -ab 0) at a glow polygon painted with the same brighttext
# (foreground 1, background 0), colortext (two colours) or mixtext (a white
# and a black glow). The two masks must agree on at least 99.5% of the
# points (an edge may fall a sample either way). The cases: one line of
# words, lines from a text file, squeezed text (negative spacing),
# proportional text with tabs (positive spacing), a spacing of 0 given,
# slanted motion vectors, colortext's and mixtext's arguments. They run on
# a font of test shapes written here (diagonals, holes joined by slits, a
# glyph narrower than the extent Radiance assumes), and on Radiance's
# helvet.fnt too when it is found ($TEXT_FONT, RAYPATH or pyradiance's
# lib). Skips (exit 0) only when pyradiance is not installed.
set -euo pipefail
cd "$(dirname "$0")/../.."

# shellcheck source=tests/radiance/env.sh
. tests/radiance/env.sh
radiance_or_skip test_text_radiance
textmask=$(radiance_tool test_text_radiance textmask) || exit 2
radiance_workdir text
failed=0

# ---- the test font: codes, vertex counts, then x y pairs (0..255, y up) ----
cat >shapes.fnt <<'EOF'
# test shapes for text patterns
32 0
# I: an upright bar
73 4  100 20  156 20  156 230  100 230
# L
76 6  40 20  200 20  200 70  95 70  95 230  40 230
# O: an octagonal ring, the hole joined to the outline by a slit
79 18  90 20  166 20  220 70  220 180  166 230  90 230  36 180  36 70  90 20
       100 60  80 80  80 170  100 190  156 190  176 170  176 80  156 60  100 60
# A: a triangle with a triangular hole
65 9  20 20  236 20  128 240  20 20  95 70  128 150  161 70  95 70  20 20
# V
86 7  110 20  146 20  236 230  196 230  128 70  60 230  20 230
# /: a slanted stroke
47 4  30 20  80 20  226 230  176 230
# .: a small square, narrower than the extent (which takes in 128)
46 4  20 20  60 20  60 60  20 60
EOF

cat >two.txt <<'EOF'
IOLA V/A
A.V IO
EOF
printf 'VIA.  LO   I/O\nA    L.O\n\nOVAL\n' >tabs.txt

helvet=${TEXT_FONT:-}
if [[ -z $helvet ]]; then
    IFS=: read -ra dirs <<<"$RAYPATH"
    for d in "${dirs[@]}"; do
        [[ -f $d/helvet.fnt ]] && { helvet=$d/helvet.fnt; break; }
    done
fi
if [[ -n $helvet ]]; then
    cp "$helvet" helvet.fnt
    cat >words.txt <<'EOF'
A silly  little
bit of text, for
rendering: some-
thing   formatted
EOF
else
    echo "test_text_radiance: helvet.fnt not found (set TEXT_FONT); the test font only"
fi

# case NAME KIND GRID(x0 y0 x1 y1 nx ny) STRINGS... -- REALS...
# KIND is bright, color or mix; the strings start with the font.
case_() {
    local name=$1 kind=$2
    local -a grid=("$3" "$4" "$5" "$6" "$7" "$8")
    shift 8
    local -a strings=() reals=()
    while [[ $1 != -- ]]; do strings+=("$1"); shift; done
    shift
    reals=("$@")
    local x0=${grid[0]} y0=${grid[1]} x1=${grid[2]} y1=${grid[3]}
    {
        case $kind in
        bright) echo "void brighttext t ${#strings[@]} ${strings[*]} 0 ${#reals[@]} ${reals[*]}"
                echo "t glow g 0 0 4 1 1 1 0" ;;
        color)  echo "void colortext t ${#strings[@]} ${strings[*]} 0 ${#reals[@]} ${reals[*]}"
                echo "t glow g 0 0 4 1 1 1 0" ;;
        mix)    echo "void glow white 0 0 4 1 1 1 0"
                echo "void glow black 0 0 4 0 0 0 0"
                echo "void mixtext g $((${#strings[@]} + 2)) white black ${strings[*]} 0 ${#reals[@]} ${reals[*]}" ;;
        esac
        echo "g polygon p 0 0 12 $x0 $y0 0 $x1 $y0 0 $x1 $y1 0 $x0 $y1 0"
    } >"$name.rad"
    if ! oconv "$name.rad" >"$name.oct" 2>"$name.err"; then
        echo "FAIL $name: oconv: $(cat "$name.err")"; failed=$((failed + 1)); return
    fi
    if ! "$textmask" -k "$kind" -g "${grid[@]}" "${strings[@]}" -- "${reals[@]}" >"$name.ours" 2>"$name.err"; then
        echo "FAIL $name: textmask: $(cat "$name.err")"; failed=$((failed + 1)); return
    fi
    "$textmask" -r -k "$kind" -g "${grid[@]}" "${strings[@]}" -- "${reals[@]}" >"$name.rays"
    if ! rtrace -h -ov -ab 0 -w "$name.oct" <"$name.rays" >"$name.rtrace" 2>"$name.err"; then
        echo "FAIL $name: rtrace: $(cat "$name.err")"; failed=$((failed + 1)); return
    fi
    # rtrace's values to '#' (foreground), '.' (background) or '?' (neither)
    local fg="1 1 1" bg="0 0 0"
    [[ $kind == color ]] && { fg="${reals[*]:9:3}"; bg="${reals[*]:12:3}"; }
    awk -v nx="${grid[4]}" -v fg="$fg" -v bg="$bg" '
        BEGIN { split(fg, f, " "); split(bg, b, " ") }
        NF >= 3 {
            df = db = 0
            for (k = 1; k <= 3; k++) { df += ($k - f[k])^2; db += ($k - b[k])^2 }
            row = row (df < 1e-4 ? "#" : db < 1e-4 ? "." : "?")
            if (length(row) == nx) { print row; row = "" }
        }' "$name.rtrace" >"$name.theirs"
    local result
    result=$(awk '
        NR == FNR { ours[FNR] = $0; next }
        {
            n = length($0); r = ours[FNR]
            if (length(r) != n) { bad = 1 }
            for (k = 1; k <= n; k++) {
                a = substr(r, k, 1); b = substr($0, k, 1)
                total++; if (a != b) differ++; if (b == "#") fg++; if (b == "?") odd++
            }
            rows++
        }
        END {
            if (rows != FNR || total == 0) bad = 1
            printf "%d %d %d %d %d\n", total, differ, fg, odd, bad
        }' "$name.ours" "$name.theirs")
    local total differ fg_count odd bad
    read -r total differ fg_count odd bad <<<"$result"
    local agree
    agree=$(awk -v t="$total" -v d="$differ" 'BEGIN { printf "%.3f", t ? 100 * (t - d) / t : 0 }')
    printf '%-22s %6d points, %5d foreground, %4d differ: %7s%% agree\n' "$name" "$total" "$fg_count" "$differ" "$agree"
    if [[ $bad != 0 || $odd != 0 ]] || ! awk -v t="$total" -v d="$differ" -v f="$fg_count" \
        'BEGIN { exit !(t > 0 && (t - d) >= 0.995 * t && f >= 0.02 * t && f <= 0.9 * t) }'; then
        echo "FAIL $name (masks differ, or rtrace gave other values: $odd; or nearly all one way)"
        paste -d' ' "$name.ours" "$name.theirs" | sed 's/^/  | /' | head -40
        failed=$((failed + 1))
    fi
}

# the test font: R = a tenth across, D = a quarter down (-y)
case_ shapes-line      bright -0.0517 -0.3031 0.8517 0.0513 360 71  shapes.fnt . IOLA V/A .O -- \
    0 0 0  .1 0 0  0 -.25 0  1 0
case_ shapes-file      bright -0.0517 -0.5531 0.8517 0.0513 360 121 shapes.fnt two.txt -- \
    0 0 0  .1 0 0  0 -.25 0  1 0
case_ shapes-squeezed  bright -0.0517 -0.5531 0.8517 0.0513 360 121 shapes.fnt two.txt -- \
    0 0 0  .1 0 0  0 -.25 0  1 0  -.2
case_ shapes-prop      bright -0.0517 -1.0531 1.6517 0.0513 480 221 shapes.fnt tabs.txt -- \
    0 0 0  .1 0 0  0 -.25 0  1 0  .15
case_ shapes-spacing0  bright -0.0517 -0.5531 1.4517 0.0513 480 121 shapes.fnt two.txt -- \
    0 0 0  .1 0 0  0 -.25 0  1 0  0
case_ shapes-slanted   bright -0.1017 -0.3031 1.0517 0.6513 400 281 shapes.fnt two.txt -- \
    0 .3 0  .09 .03 0  .06 -.24 0  1 0  -.1
case_ shapes-color     color  -0.0517 -0.5531 1.0517 0.0513 420 121 shapes.fnt two.txt -- \
    0 0 0  .1 0 0  0 -.25 0  .9 .5 .2  .1 .3 .05  -.05
case_ shapes-mix       mix    -0.0517 -0.3031 0.8517 0.0513 360 71  shapes.fnt . A/V IO -- \
    0 0 0  .1 0 0  0 -.25 0
if [[ -n $helvet ]]; then
    case_ helvet-line     bright -0.0517 -0.3031 1.3517 0.0513 560 71  helvet.fnt . Hello, World! -- \
        0 0 0  .1 0 0  0 -.25 0  1 0
    case_ helvet-file     bright -0.0517 -1.0531 1.7517 0.0513 540 221 helvet.fnt words.txt -- \
        0 0 0  .1 0 0  0 -.25 0  1 0
    case_ helvet-squeezed bright -0.0517 -1.0531 1.8517 0.0513 600 221 helvet.fnt words.txt -- \
        0 0 0  .1 0 0  0 -.25 0  1 0  -.2
    case_ helvet-prop     bright -0.0517 -1.0531 1.8517 0.0513 600 221 helvet.fnt words.txt -- \
        0 0 0  .1 0 0  0 -.25 0  1 0  .15
    case_ helvet-color    color  -0.1017 -0.0531 1.2517 0.7513 520 241 helvet.fnt . Color text -- \
        0 .3 0  .09 .03 0  .06 -.24 0  1 .1 .1  .1 .1 1  -.2
    # patterns.mat of Radiance's test suite: R along +y, D along +x
    case_ helvet-patterns  color  -5.6217 0.7017 -5.3517 1.2013 108 400 helvet.fnt . Color -- \
        -5.6 .75 .5  0 .08 0  .2 0 0  1 .1 .1  .1 .1 1  -.2
fi

if [[ $failed -gt 0 ]]; then
    echo "test_text_radiance: $failed failed"
    exit 1
fi
echo "test_text_radiance: all agree"
