#!/usr/bin/env bash
# Flicker regression: a tiny walk through a room lit only indirectly
# (scenes/checks/indirect.rad: a panel shining at the ceiling, a baffle hiding
# it), 12 frames at 64x48, -ab 2; see tests/flicker/flicker.sh.
set -euo pipefail
: "${ICGRID:?set ICGRID to the icgrid executable}"
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-flicker.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=tests/flicker/flicker.sh
source tests/flicker/flicker.sh
flicker_walk indirect scenes/checks/indirect.rad tests/flicker/indirect.keys.vf 12 3 \
    -ab 2 -aa 0.15 -ad 256 -as 64 -ar 64
