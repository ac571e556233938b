#!/usr/bin/env bash
# Flicker regression: the doorway walk through a glass screen
# (scenes/doorway/glass.rad: the back wall's penumbrae seen through the pane,
# room A reflected in it), 12 frames at 64x48, -ab 2; see tests/flicker/flicker.sh.
set -euo pipefail
: "${ICGRID:?set ICGRID to the icgrid executable}"
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
tmp=$(mktemp -d "${TMPDIR:-/tmp}/icgrid-flicker.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=tests/flicker/flicker.sh
source tests/flicker/flicker.sh
flicker_walk glass scenes/doorway/glass.rad scenes/doorway/walk.keys.vf 12 3 \
    -ab 2 -aa 0.15 -ad 256 -as 64 -ar 64
