#!/usr/bin/env bash
# Flicker regression: a tiny walk past the doorway's penumbrae
# (scenes/doorway: a room lit only through a doorway by a lamp in the next
# room), 12 frames at 64x48, -ab 2; see tests/flicker/flicker.sh.
set -euo pipefail
: "${ICGRID:?set ICGRID to the icgrid executable}"
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-flicker.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=tests/flicker/flicker.sh
source tests/flicker/flicker.sh
flicker_walk doorway scenes/doorway/doorway.rad scenes/doorway/walk.keys.vf 12 3 \
    -ab 2 -aa 0.15 -ad 256 -as 64 -ar 64
