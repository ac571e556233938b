#!/usr/bin/env python3
"""Plans the cases of scripts/radiance-suite.sh from one Radiance `rad` input
file (.rif): which files oconv and icgrid load, in which order, and the rpict
and icgrid command lines of each view.  Standard library only.

    rif.py SUITE_DIR NAME.rif PLAN_DIR SIZE AD SPP

SUITE_DIR is the (copied) suite folder, where the scene files are and where
files for inline commands are written.  Writes PLAN_DIR/NAME/:

  oconv       oconv's options and scene arguments (NUL-separated), as rad
              hands them over: every `materials` value, then every `scene`
              value; a quoted value ("!xform -m gold ./vase.rad") is one
              argument, a command oconv runs
  illum       the `illum` files (mkillum input), NUL-separated; empty if none
  mkillum     mkillum's options (the `mkillum` variable)
  icgrid      the scene files icgrid loads: the same list, each inline
              command written to SUITE_DIR/NAME-cmdK.rad, then NAME-mkillum.rad
              (mkillum's output, which rad puts in place of the illum files)
  missing     referenced input files that exist neither in SUITE_DIR nor on
              Radiance's library path, one a line
  error       why rad could not plan the views (only when nothing is missing)
  views       the view names, one a line
  VIEW.rpict  rpict's arguments but the octree: the view and the options rad
              gives rpict (`rad -n -e`: its quality settings, render=, rpict=),
              then the suite's: -ab 1 -aa 0 -ad AD -as 0 -ps 1 -pj 0 -pa 0
              and 4 x SIZE (pfilt reduces it to SIZE)
  VIEW.icgrid icgrid's arguments but the output and the scene: the view with
              -vf files read in, the options rad gives rpict that change the
              picture, then -ab 1 -aa 0 -pa 0, SIZE, --spp SPP and --seed 0
  VIEW.note   the options rpict gets that icgrid does not (sampling details)
"""

import os
import re
import shlex
import subprocess
import sys

# rad's variables this plan uses, with the fewest letters rad accepts for
# each (`mat = ...` is materials, `object = ...` objects); case is ignored
VARIABLES = {
    "materials": 3, "scene": 3, "objects": 3, "illum": 3, "render": 3,
    "rpict": 3, "oconv": 3, "mkillum": 3, "view": 2, "pfilt": 2,
}

# option arity beyond the usual one value
THREE = {"-vp", "-vd", "-vu", "-av", "-me", "-ma"}
TWO = {"-cw"}

# rpict options that only set how the integral is sampled or where output
# goes: the suite sets its own (-aa 0, -ad, -ps, -pj), icgrid does not get
# them. Every other option goes to icgrid too, under rpict's name: those that
# change the picture (-bv-, -cs 18, -lr, -av, ...) icgrid renders or refuses.
SAMPLING_ONLY = {
    "-ab", "-aa", "-ad", "-as", "-ar", "-af", "-ps", "-pt", "-pj", "-pm", "-pd",
    "-ms", "-u", "-x", "-y", "-pa", "-t", "-e", "-o", "-n", "-S", "-r", "-ro",
    "-z", "-w",
}

# file name endings that name an input file in a scene file or a command
INPUT_ENDINGS = (".rad", ".mat", ".rtm", ".xml", ".hdr", ".pic", ".dat", ".cal",
                 ".octf", ".oct", ".tif", ".pts", ".obj", ".mgf", ".fnt")


def read_rif(path):
    """The rif's variables: name -> list of values, in file order."""
    text = open(path, encoding="utf-8").read()
    text = re.sub(r"\\\n", " ", text)
    values = {}
    for line in text.splitlines():
        if line.lstrip().startswith("#"):
            continue
        m = re.match(r"\s*([A-Za-z]+)\s*=(.*)", line)
        if not m:
            continue
        name = canonical(m.group(1))
        if name:
            values.setdefault(name, []).append(m.group(2).strip())
    return values


def canonical(name):
    low = name.lower()
    for full, least in VARIABLES.items():
        if len(low) >= least and full.startswith(low):
            return full
    return None


def words(values):
    out = []
    for v in values:
        out.extend(shlex.split(v))
    return out


def split_options(tokens):
    """[(option, [values])] in order; a token of the form -xx+ / -xx- is a switch."""
    out = []
    i = 0
    while i < len(tokens):
        t = tokens[i]
        if t.startswith("-vt") or re.fullmatch(r"-[a-zA-Z]+[+-]", t) or not t.startswith("-"):
            out.append((t, []))
            i += 1
            continue
        n = 3 if t in THREE else 2 if t in TWO else 1
        out.append((t, tokens[i + 1:i + 1 + n]))
        i += 1 + n
    return out


def option_name(opt):
    """-u+ -> -u, -bv- -> -bv, -vta -> -vt"""
    if opt.startswith("-vt"):
        return "-vt"
    return re.sub(r"[+-]$", "", opt) if len(opt) > 2 else opt


def expand_at(opts, folder):
    """@file options replaced by the file's options, as rpict reads them."""
    out = []
    for opt, vals in opts:
        if opt.startswith("@"):
            with open(os.path.join(folder, opt[1:]), encoding="utf-8") as f:
                out.extend(expand_at(split_options(f.read().split()), folder))
        else:
            out.append((opt, vals))
    return out


def flat_view(view_opts, folder):
    """A view's options with -vf files read in, the later winning."""
    merged = {}
    for opt, vals in view_opts:
        if opt == "-vf":
            with open(os.path.join(folder, vals[0]), encoding="utf-8") as f:
                for line in f:
                    if "-v" in line and not line.lstrip().startswith("#"):
                        toks = line.split()
                        first = next(i for i, t in enumerate(toks) if t.startswith("-v"))
                        for o, v in split_options(toks[first:]):
                            merged[option_name(o)] = (o, v)
                        break
        else:
            merged[option_name(opt)] = (opt, vals)
    out = []
    for o, v in merged.values():
        out.append(o)
        out.extend(v)
    return out


def last_wins(opts):
    merged = {}
    for opt, vals in opts:
        merged.pop(option_name(opt), None)
        merged[option_name(opt)] = (opt, vals)
    return list(merged.values())


def library_path():
    return [p for p in os.environ.get("RAYPATH", ".").split(":") if p]


def referenced(path, folder, seen, missing):
    """Walks a scene file (and what its commands include) for missing inputs."""
    if path in seen:
        return
    seen.add(path)
    try:
        text = open(path, encoding="utf-8", errors="replace").read()
    except OSError:
        return
    text = re.sub(r"\\\n", " ", text)
    for line in text.splitlines():
        if line.lstrip().startswith("#"):
            continue
        for tok in line.replace("|", " ").split():
            check_word(tok, folder, seen, missing)


def check_word(tok, folder, seen, missing):
    tok = tok.strip("'\"")
    if not tok.lower().endswith(INPUT_ENDINGS) or tok.startswith("-") or "=" in tok:
        return
    where = [os.path.join(folder, tok)] + [os.path.join(p, tok) for p in library_path()]
    found = next((w for w in where if os.path.isfile(w)), None)
    if found is None:
        if tok not in missing:
            missing.append(tok)
    elif tok.endswith((".rad", ".mat")):
        referenced(found, folder, seen, missing)


def scene_items(values):
    """Each value's words; a quoted "!command" stays one argument."""
    return words(values)


def write_nul(path, items):
    with open(path, "w", encoding="utf-8") as f:
        f.write("".join(i + "\0" for i in items))


def rad_rpict_lines(folder, rif):
    """rpict's argument lists of each view as `rad -n -e` would run it."""
    run = subprocess.run(["rad", "-n", "-e", rif], cwd=folder, capture_output=True, text=True)
    if run.returncode != 0:
        return None, (run.stderr.strip().splitlines() or ["rad failed"])[-1]
    lines = []
    for line in run.stdout.splitlines():
        if line.split()[:1] != ["rpict"]:
            continue
        toks = shlex.split(line)
        if "/dev/null" in toks:  # the overture, which only fills the ambient file
            continue
        cut = toks.index(">") if ">" in toks else len(toks)
        lines.append(toks[1:cut - 1])  # the octree goes: the suite builds its own
    return lines, None


def plan(folder, rif_name, plan_dir, size, ad, spp):
    name = rif_name[:-4]
    out = os.path.join(plan_dir, name)
    os.makedirs(out, exist_ok=True)
    rif = read_rif(os.path.join(folder, rif_name))
    items = scene_items(rif.get("materials", [])) + scene_items(rif.get("scene", []))
    illum = scene_items(rif.get("illum", []))
    write_nul(os.path.join(out, "oconv"), words(rif.get("oconv", [])) + items)
    write_nul(os.path.join(out, "illum"), illum)
    write_nul(os.path.join(out, "mkillum"), words(rif.get("mkillum", [])))
    icgrid_files = []
    for k, item in enumerate(items):
        if item.startswith("!"):
            cmd = f"{name}-cmd{k}.rad"
            with open(os.path.join(folder, cmd), "w", encoding="utf-8") as f:
                f.write(f"# {rif_name}: a quoted scene value, as oconv runs it\n{item}\n")
            icgrid_files.append(cmd)
        else:
            icgrid_files.append(item)
    if illum:
        icgrid_files.append(f"{name}-mkillum.rad")
    write_nul(os.path.join(out, "icgrid"), icgrid_files)

    missing, seen = [], set()
    for item in items + illum:
        for tok in shlex.split(item[1:]) if item.startswith("!") else [item]:
            check_word(tok, folder, seen, missing)
    with open(os.path.join(out, "missing"), "w", encoding="utf-8") as f:
        f.write("".join(m + "\n" for m in missing))

    views = [shlex.split(v) for v in rif.get("view", [])]
    with open(os.path.join(out, "views"), "w", encoding="utf-8") as f:
        f.write("".join(v[0] + "\n" for v in views))
    if missing:
        return
    lines, error = rad_rpict_lines(folder, rif_name)
    if error is None and len(lines) != len(views):
        error = f"rad -n -e gave {len(lines)} rpict commands for {len(views)} views"
    if error is not None:
        with open(os.path.join(out, "error"), "w", encoding="utf-8") as f:
            f.write(error + "\n")
        return
    for view, args in zip(views, lines):
        write_view(folder, out, view[0], args, size, ad, spp)


def write_view(folder, out, view, args, size, ad, spp):
    opts = split_options(args)
    view_opts = [(o, v) for o, v in opts if o.startswith("-v")]
    render = [(o, v) for o, v in opts if not o.startswith("-v") and o != "-af"]
    rpict = [t for o, v in opts if o != "-af" for t in [o] + v]
    rpict += ["-ab", "1", "-aa", "0", "-ad", str(ad), "-as", "0", "-ps", "1", "-pj", "0",
              "-pa", "0", "-x", str(4 * size), "-y", str(4 * size)]
    write_nul(os.path.join(out, view + ".rpict"), rpict)
    icgrid, dropped = flat_view(view_opts, folder), []
    for opt, vals in last_wins(expand_at(render, folder)):
        base = option_name(opt)
        if base not in SAMPLING_ONLY:
            icgrid += [opt] + vals
        else:
            dropped.append(" ".join([opt] + vals))
    icgrid += ["-ab", "1", "-aa", "0", "-pa", "0", "-x", str(size), "-y", str(size),
               "--spp", str(spp), "--seed", "0"]
    write_nul(os.path.join(out, view + ".icgrid"), icgrid)
    with open(os.path.join(out, view + ".note"), "w", encoding="utf-8") as f:
        f.write(" ".join(dropped) + "\n")


def main(argv):
    if len(argv) != 7:
        sys.stderr.write(__doc__)
        return 2
    folder, rif_name, plan_dir = argv[1], argv[2], argv[3]
    size, ad, spp = (int(a) for a in argv[4:7])
    plan(folder, rif_name, plan_dir, size, ad, spp)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
