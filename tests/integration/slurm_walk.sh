# tests/integration/slurm_walk.sh: what the Slurm pipeline tests share
# (sourced by test_pipeline_slurm.sh and test_pipeline_slurm_faults.sh): a
# folder $tmp, a one-node cluster of this machine in $tmp/cluster
# (scripts/grid/slurm-local.sh; stopped, and $tmp removed, at exit) with its
# client environment, and a six-frame walk into the Cornell box,
# $tmp/walk.vf. NAME names the folder.
# shellcheck shell=bash
: "${ICGRID:?set ICGRID to the icgrid executable}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-$NAME.XXXXXX")
trap 'scripts/grid/slurm-local.sh stop "$tmp/cluster" >/dev/null 2>&1 || true; rm -rf "$tmp"' EXIT

scripts/grid/slurm-local.sh start "$tmp/cluster" >/dev/null
# shellcheck source=/dev/null
. "$tmp/cluster/env"

cat >"$tmp/keys.vf" <<'VF'
-vtv -vp 278 273 -800 -vd 0 0 1 -vu 0 1 0 -vh 39.3 -vv 39.3
-vtv -vp 300 260 -450 -vd -0.05 0 1 -vu 0 1 0 -vh 45 -vv 45
-vtv -vp 330 250 -100 -vd -0.25 -0.05 1 -vu 0 1 0 -vh 55 -vv 55
VF
"$ICGRID" path --frames 6 "$tmp/keys.vf" >"$tmp/walk.vf"
