#!/usr/bin/env bash
# timeout: 300
# src/radfile's readers against Radiance 6.0 (pyradiance), through
# build/tools/radfile_dump:
#  1. scenes (tests/data/radfile/tiny.rad and several of
#     /work/shared/radiance-tests) frozen with `oconv -f`: the dump matches
#     the scene text primitive by primitive (inline commands run, quotes,
#     aliases; reals within 1e-6 relative);
#  2. porsche.octf (whose scene files are not at hand): its dump, frozen
#     again with oconv -f, holds as many objects as Radiance wrote and traces
#     20000 rays (rtrace: distance, modifier, surface, normal) exactly alike;
#  3. meshes: obj2mesh of cab.obj and tiny.obj dumped back to .obj have the
#     .obj's vertices (within 1e-6 relative) and its area; woman.rtm dumped,
#     compiled again with obj2mesh and traced against the original agrees;
#  4. a non-frozen octree and truncated files fail with exit status 2.
# Skips (exit 0) only when pyradiance is not installed.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
TOOLS=${TOOLS:-$PWD/build/tools}
# shellcheck source=tests/radiance/env.sh
. tests/radiance/env.sh
if ! radiance_env; then
    echo "test_radfile: skipped, pyradiance is not installed"
    exit 0
fi
DUMP=$TOOLS/radfile_dump
[[ -x $DUMP ]] || { echo "test_radfile: $DUMP is missing (make build/tools/radfile_dump)" >&2; exit 2; }
SHARED=${RADIANCE_TESTS:-/work/shared/radiance-tests}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-radfile.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail=0
# shellcheck source=tests/integration/check.sh
. tests/integration/check.sh

# radcmp.py REFERENCE.rad DUMP.rad: primitive by primitive; inline commands
# of the reference run in its folder.
cat >"$tmp/radcmp.py" <<'PY'
import os, shlex, subprocess, sys

def words(text, where):
    out = []
    for line in text.replace('\\\n', ' ').splitlines():
        s = line.strip()
        if s.startswith('!'):
            cmd = s[1:]
            r = subprocess.run(cmd, shell=True, cwd=where, capture_output=True, text=True, check=True)
            out += words(r.stdout, where)
            continue
        if '#' in line:
            line = line[:line.index('#')]
        out += shlex.split(line, posix=True)
    return out

def prims(ws):
    i, out = 0, []
    while i < len(ws):
        mod, typ, name = ws[i:i + 3]
        i += 3
        if typ == 'alias':
            out.append((mod, typ, name, [ws[i]], 0, []))
            i += 1
            continue
        ns = int(ws[i]); s = ws[i + 1:i + 1 + ns]; i += 1 + ns
        ni = int(ws[i]); i += 1 + ni
        nr = int(ws[i]); r = [float(x) for x in ws[i + 1:i + 1 + nr]]; i += 1 + nr
        out.append((mod, typ, name, s, ni, r))
    return out

def load(path):
    return prims(words(open(path).read(), os.path.dirname(os.path.abspath(path))))

ref = []
for p in sys.argv[1:-1]:
    ref += load(p)
got = load(sys.argv[-1])
# Radiance keeps a pass-through alias as its target: `void alias N T` of a
# target under void reads back as `inherit alias N T`
mods = {}
for k, p in enumerate(ref):
    if p[1] == 'alias' and p[0] == 'void' and mods.get(p[3][0]) == 'void':
        ref[k] = ('inherit',) + p[1:]
    mods[p[2]] = ref[k][0] if p[1] != 'alias' else mods.get(p[3][0])
if len(ref) != len(got):
    sys.exit(f'{len(ref)} primitives in the text, {len(got)} read')
for k, (a, b) in enumerate(zip(ref, got)):
    if a[:4] != b[:4] or a[4] != b[4] or len(a[5]) != len(b[5]):
        sys.exit(f'primitive {k + 1}: {a[:5]} vs {b[:5]}')
    for j, (x, y) in enumerate(zip(a[5], b[5])):
        if abs(x - y) > 1e-6 * max(1.0, abs(x), abs(y)):
            sys.exit(f'primitive {k + 1} ({a[2]}): real {j + 1}: {x} vs {y}')
print(f'same: {len(ref)} primitives')
PY

# objcmp.py ORIGINAL.obj DUMP.obj: every vertex the dump uses is a vertex of
# the original (1e-6 relative to the mesh's size) and every vertex the
# original's faces use is in the dump; the faces' areas agree.
cat >"$tmp/objcmp.py" <<'PY'
import math, sys

def read(path):
    v, faces = [], []
    for line in open(path):
        w = line.split()
        if not w:
            continue
        if w[0] == 'v':
            v.append(tuple(float(x) for x in w[1:4]))
        elif w[0] == 'f':
            faces.append([int(x.split('/')[0]) for x in w[1:]])
    faces = [[i - 1 if i > 0 else len(v) + i for i in f] for f in faces]
    return v, faces

def area(v, f):
    # the polygon's vector area (exact for any planar polygon however split)
    s = [0.0, 0.0, 0.0]
    for k in range(1, len(f) - 1):
        a, b, c = v[f[0]], v[f[k]], v[f[k + 1]]
        u = [b[i] - a[i] for i in range(3)]; w = [c[i] - a[i] for i in range(3)]
        x = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
        s = [s[i] + x[i] for i in range(3)]
    return 0.5 * math.sqrt(sum(c * c for c in s))

ov, of = read(sys.argv[1])
dv, df = read(sys.argv[2])
used = sorted({i for f in of for i in f})
lo = [min(ov[i][k] for i in used) for k in range(3)]
hi = [max(ov[i][k] for i in used) for k in range(3)]
tol = 1e-6 * max(max(hi[k] - lo[k] for k in range(3)), max(abs(x) for k in range(3) for x in (lo[k], hi[k])))
cell = lambda p: tuple(int(math.floor(p[k] / (100 * tol))) for k in range(3))
grid = {}
for i in used:
    grid.setdefault(cell(ov[i]), []).append(i)
def match(p):
    # every vertex of the original at that place (obj files repeat them)
    c, found = cell(p), []
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            for dz in (-1, 0, 1):
                for i in grid.get((c[0] + dx, c[1] + dy, c[2] + dz), []):
                    if all(abs(ov[i][k] - p[k]) <= tol for k in range(3)):
                        found.append(i)
    return found
hit = set()
for f in df:
    for i in f:
        m = match(dv[i])
        if not m:
            sys.exit(f'dump vertex {dv[i]} is no vertex of {sys.argv[1]}')
        hit.update(m)
# vertices only degenerate faces use may be dropped
missing = [i for i in used if i not in hit and any(i in f and area(ov, f) > 0 for f in of)]
if missing:
    sys.exit(f'{len(missing)} vertices of {sys.argv[1]} are missing, the first {ov[missing[0]]}')
oa = sum(area(ov, f) for f in of)
da = sum(area(dv, f) for f in df)
if abs(oa - da) > 1e-6 * oa:
    sys.exit(f'area {oa} in {sys.argv[1]}, {da} in the dump')
print(f'same geometry: {len(used)} vertices, {len(of)} faces as {len(df)} triangles, area {oa:.6g}')
PY

# raycmp.py A B: rtrace -oLmsn outputs agree (distances 1e-5 relative,
# normals 1e-3, names equal).  A hit at the same distance on another
# modifier is a tie between coincident triangles (woman.rtm has some),
# which the order of the triangles decides: up to 1 in 2000 rays may tie.
cat >"$tmp/raycmp.py" <<'PY'
import sys
a = open(sys.argv[1]).read().split('\n'); b = open(sys.argv[2]).read().split('\n')
if len(a) != len(b):
    sys.exit('different number of rays')
bad = hits = ties = 0
for x, y in zip(a, b):
    x, y = x.split(), y.split()
    if not x:
        continue
    hits += x[1] != '*'
    dist = abs(float(x[0]) - float(y[0])) <= 1e-5 * max(1, abs(float(x[0])))
    same = dist and x[1:3] == y[1:3]
    same = same and all(abs(float(p) - float(q)) <= 1e-3 for p, q in zip(x[3:], y[3:]))
    ties += dist and x[1] != y[1]
    bad += not same
rays = len(a) - 1
if bad > ties or ties * 2000 > rays:
    sys.exit(f'{bad} of {rays} rays differ ({ties} of them ties)')
print(f'same: {rays} rays, {hits} hits' + (f', {ties} ties between coincident triangles' if ties else ''))
PY

# rays.py CX CY CZ R: 20000 rays from a sphere of radius R towards its middle
cat >"$tmp/rays.py" <<'PY'
import math, random, sys
c = [float(x) for x in sys.argv[1:4]]; r = float(sys.argv[4])
random.seed(1)
for _ in range(20000):
    u = random.uniform(-1, 1); t = random.uniform(0, 2 * math.pi); s = math.sqrt(1 - u * u)
    o = [c[0] + r * s * math.cos(t), c[1] + r * s * math.sin(t), c[2] + r * u]
    p = [c[k] + random.uniform(-0.3, 0.3) * r for k in range(3)]
    print(*o, *[p[k] - o[k] for k in range(3)])
PY

row() { printf '%-44s %s\n' "$1" "$2"; }

# 1. scenes frozen and read back
cp -r tests/data/radfile "$tmp/data"
cp "$SHARED"/*.rad "$SHARED"/*.mat "$SHARED"/*.cal "$tmp/data/" 2>/dev/null || true
scenes=(
    "tiny.rad"
    "basic.mat diorama_walls.rad closed_end.rad front_cap.rad"
    "basic.mat ball_in_cube.rad"
    "basic.mat spotcones.rad"
    "basic.mat torus.rad"
    "basic.mat constellation.rad"
    "basic.mat gymbal2.rad"
)
for sc in "${scenes[@]}"; do
    # shellcheck disable=SC2086
    if ! (cd "$tmp/data" && oconv -f $sc >"$tmp/scene.octf" 2>"$tmp/err"); then
        row "$sc" "skipped (oconv: $(head -1 "$tmp/err"))"
        continue
    fi
    if ! "$DUMP" "$tmp/scene.octf" >"$tmp/scene.rad" 2>"$tmp/err"; then
        row "$sc" "FAIL: $(cat "$tmp/err")"; fail=$((fail + 1)); continue
    fi
    # shellcheck disable=SC2086
    if out=$(cd "$tmp/data" && python3 "$tmp/radcmp.py" $sc "$tmp/scene.rad" 2>&1); then
        row "$sc" "$out"
    else
        row "$sc" "FAIL: $out"; fail=$((fail + 1))
    fi
done

# 2. porsche.octf: frozen again from its dump, traced alike
if [[ -r $SHARED/porsche.octf ]]; then
    getinfo "$SHARED/porsche.octf" | sed -n 's/^[[:space:]]*\(oconv.*\)/porsche.octf was made by: \1/p'
    "$DUMP" "$SHARED/porsche.octf" >"$tmp/porsche.rad"
    oconv -f "$tmp/porsche.rad" >"$tmp/porsche2.octf"
    # the object count oconv writes after the cube and the empty file list
    count() { python3 -c '
import sys
d = open(sys.argv[1], "rb").read(); i = d.index(b"\n\n") + 2
size = int.from_bytes(d[i:i + 2], "big") - 283; i += 2
for _ in range(5):
    i = d.index(b"\0", i) + 1
print(int.from_bytes(d[i:i + size], "big"))' "$1"; }
    n1=$(count "$SHARED/porsche.octf"); n2=$(count "$tmp/porsche2.octf")
    n3=$(grep -c '^$' "$tmp/porsche.rad")
    if [[ $n1 == "$n2" && $n1 == "$n3" ]]; then
        row "porsche.octf objects" "same: $n1 (Radiance's count, the dump's, oconv -f of the dump's)"
    else
        row "porsche.octf objects" "FAIL: $n1 in the file, $n3 dumped, $n2 after oconv -f"; fail=$((fail + 1))
    fi
    read -r x y z s < <("$DUMP" -b "$SHARED/porsche.octf")
    # shellcheck disable=SC2046
    python3 "$tmp/rays.py" $(python3 -c "print($x+$s/2, $y+$s/2, $z+$s/2, $s)") >"$tmp/rays"
    rtrace -w -h -ab 0 -oLmsn "$SHARED/porsche.octf" <"$tmp/rays" >"$tmp/r1"
    rtrace -w -h -ab 0 -oLmsn "$tmp/porsche2.octf" <"$tmp/rays" >"$tmp/r2"
    if out=$(python3 "$tmp/raycmp.py" "$tmp/r1" "$tmp/r2" 2>&1); then
        row "porsche.octf traced vs its dump" "$out"
    else
        row "porsche.octf traced vs its dump" "FAIL: $out"; fail=$((fail + 1))
    fi
else
    row "porsche.octf" "skipped ($SHARED/porsche.octf is missing)"
fi

# 3. meshes
objs=("$tmp/data/tiny.obj")
[[ -r $SHARED/cab.obj ]] && objs+=("$SHARED/cab.obj")
for obj in "${objs[@]}"; do
    name=$(basename "$obj")
    args=()
    [[ $name == tiny.obj ]] && args=(-a "$tmp/data/tiny_mats.rad")
    obj2mesh -w "${args[@]}" "$obj" "$tmp/m.rtm"
    "$DUMP" "$tmp/m.rtm" >"$tmp/m.obj"
    if out=$(python3 "$tmp/objcmp.py" "$obj" "$tmp/m.obj" 2>&1); then
        row "$name (obj2mesh)" "$out"
    else
        row "$name (obj2mesh)" "FAIL: $out"; fail=$((fail + 1))
    fi
done
if [[ -r $SHARED/woman.rtm ]]; then
    "$DUMP" "$SHARED/woman.rtm" >"$tmp/woman.obj"
    "$DUMP" -m "$SHARED/woman.rtm" >"$tmp/woman_mats.rad"
    obj2mesh -w -a "$tmp/woman_mats.rad" "$tmp/woman.obj" "$tmp/woman2.rtm"
    for m in woman woman2; do
        f=$SHARED/woman.rtm; [[ $m == woman2 ]] && f=$tmp/woman2.rtm
        printf 'void mesh woman\n1 %s\n0\n0\n' "$f" >"$tmp/$m.rad"
        oconv "$tmp/$m.rad" >"$tmp/$m.oct"
    done
    # the mesh's cube, from oconv's octree of it
    read -r x y z s < <(python3 -c '
import sys
d = open(sys.argv[1], "rb").read(); i = d.index(b"\n\n") + 4
v = []
for _ in range(4):
    j = d.index(b"\0", i); v.append(float(d[i:j])); i = j + 1
print(*v)' "$tmp/woman.oct")
    # shellcheck disable=SC2046
    python3 "$tmp/rays.py" $(python3 -c "print($x+$s/2, $y+$s/2, $z+$s/2, $s)") >"$tmp/rays"
    rtrace -w -h -ab 0 -oLmsn "$tmp/woman.oct" <"$tmp/rays" >"$tmp/r1"
    rtrace -w -h -ab 0 -oLmsn "$tmp/woman2.oct" <"$tmp/rays" >"$tmp/r2"
    if out=$(python3 "$tmp/raycmp.py" "$tmp/r1" "$tmp/r2" 2>&1); then
        row "woman.rtm traced vs its dump (obj2mesh)" "$out"
    else
        row "woman.rtm traced vs its dump (obj2mesh)" "FAIL: $out"; fail=$((fail + 1))
    fi
fi

# 4. refused
check "non-frozen octree" 2 "oconv -f" "$DUMP" "$tmp/data/unfrozen.oct"
head -c 700 "$tmp/data/tiny.octf" >"$tmp/cut.octf"
check "truncated octree" 2 "truncated octree" "$DUMP" "$tmp/cut.octf"
head -c 900 "$tmp/data/tiny.rtm" >"$tmp/cut.rtm"
check "truncated mesh" 2 "truncated mesh" "$DUMP" "$tmp/cut.rtm"
check "a scene text as octree" 2 "not a Radiance octree" "$DUMP" "$tmp/data/tiny.rad"

if [[ $fail -ne 0 ]]; then
    echo "test_radfile: $fail failed"
    exit 1
fi
echo "test_radfile: all passed"
