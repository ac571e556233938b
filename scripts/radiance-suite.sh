#!/usr/bin/env bash
# scripts/radiance-suite.sh: Radiance's own render tests (../shared/radiance-tests,
# docs/RADIANCE.md "Radiance's own render tests") rendered by icgrid and by
# Radiance 6.0's rpict, one table row per (rif, view): whether icgrid loads
# the scene (if not, its first error), both mean luminances, their ratio, the
# relative RMSE and both times.
#
# Each .rif is planned by scripts/radiance/rif.py: the scene files in rad's
# order (materials, scene, then mkillum's output for the illum files), the
# view, and the options `rad -n -e` gives rpict, at -ab 1 and -aa 0. rpict
# renders at 4 x SIZE (-ps 1 -pj 0) and pfilt box-filters it to SIZE, as
# tests/radiance/compare.sh does; icgrid renders SIZE with --spp samples.
# Both run in a copy of the suite, to which the stand-in for the missing
# sunset.hdr is added (a gensky sky, see make_sky), and one for Radiance's
# font helvet.fnt, which pyradiance lacks (make_font); scenes that need the
# other missing files (vase.rtm, blinds20c.xml) are "missing input" rows.
#
# This file is the driver; the phases, in the order main runs them, are in
# scripts/radiance/: suite-options.sh (the command line), suite-standins.sh
# (the copy of the suite, make_sky, make_font), suite-plan.sh (the cases,
# rif.py's plans), suite-octree.sh (oconv, mkillum), suite-case.sh (rpict,
# icgrid and imgcmp on one case), suite-report.sh (the table, --check);
# suite-common.sh has the helpers they share.
#
# usage: scripts/radiance-suite.sh [options]
#   --out FILE      the Markdown table (default out/radiance-suite.md)
#   --suite DIR     the suite (default ../shared/radiance-tests, or $RADIANCE_SUITE)
#   --work DIR      work folder, kept (default a temporary one, removed)
#   --size N        picture size (default 64; --quick 16)
#   --ad N          rpict's -ad at -aa 0 (default 64; --quick 16)
#   --spp N         icgrid's samples a pixel (default 256; --quick 32)
#   --timeout S     time limit of each render, and of each mkillum (default 240)
#   --only "R V"    only view V of R.rif (repeatable)
#   --quick         small and few samples, only the cases of --expected
#   --expected FILE "rif view" lines that must load (default
#                   tests/radiance/suite-expected-load.txt)
#   --check         exit 1 if a case icgrid loads is not within 5% of rpict's
#                   mean luminance, or a case of --expected does not load
# env: ICGRID (default bin/icgrid), TOOLS (default build/tools: imgcmp).
# Exits 0 when it ran (the table is a report), 2 on bad usage.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck source=tests/radiance/env.sh
. "$root/tests/radiance/env.sh"
# shellcheck source=scripts/radiance/suite-common.sh
. "$root/scripts/radiance/suite-common.sh"
# shellcheck source=scripts/radiance/suite-options.sh
. "$root/scripts/radiance/suite-options.sh"
# shellcheck source=scripts/radiance/suite-standins.sh
. "$root/scripts/radiance/suite-standins.sh"
# shellcheck source=scripts/radiance/suite-plan.sh
. "$root/scripts/radiance/suite-plan.sh"
# shellcheck source=scripts/radiance/suite-octree.sh
. "$root/scripts/radiance/suite-octree.sh"
# shellcheck source=scripts/radiance/suite-case.sh
. "$root/scripts/radiance/suite-case.sh"
# shellcheck source=scripts/radiance/suite-report.sh
. "$root/scripts/radiance/suite-report.sh"

main() {
    parse_args "$@"
    radiance_env || exit 2
    find_tools
    if [[ -z $work ]]; then
        work=$(mktemp -d "${TMPDIR:-/tmp}/radiance-suite.XXXXXX")
        trap 'rm -rf "$work"' EXIT
    fi
    mkdir -p "$work"
    work=$(realpath "$work")
    copy_suite
    plan_rifs
    : >"$work/rows.tsv"
    local rif view
    while read -r rif view; do
        # a case's failure is its row; this only catches the script's own slips
        run_case "$rif" "$view" </dev/null || echo "radiance-suite: $rif $view: the script failed on it" >&2
    done < <(wanted)
    report
    if ((check)); then
        verdict || exit 1
    fi
    return 0
}

main "$@"
