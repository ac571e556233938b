#!/usr/bin/env bash
# make bench: every benchmark, each printing its figures.
set -euo pipefail
cd "$(dirname "$0")/.."
: "${BUILD:=build}"
echo "== bench/raytrace: raw Embree vs the renderer =="
"$BUILD/bench/raytrace" scenes/cornell/default.vf bench/scenes/bunny.rad
echo
echo "== Radiance 6.0 comparison (rpict -aa 0 -lw 0 vs icgrid -aa 0), 64x64 =="
ICGRID=${ICGRID:-$PWD/bin/icgrid} TOOLS=${TOOLS:-$PWD/$BUILD/tools} RADIANCE_SIZE=64 \
    tests/integration/test_radiance.sh
echo
echo "== materials against rpict, by angle band over spheres, at 8 x 128 pixels (-ab 1: 8 x 96) =="
ICGRID=${ICGRID:-$PWD/bin/icgrid} TOOLS=${TOOLS:-$PWD/$BUILD/tools} GLOSS_SIZE=128 \
    tests/integration/test_radiance_gloss.sh
ICGRID=${ICGRID:-$PWD/bin/icgrid} TOOLS=${TOOLS:-$PWD/$BUILD/tools} GLOSS_SIZE=96 \
    tests/integration/test_radiance_ab1.sh
echo
echo "== bench/icache_micro: the cache with 10^6 records =="
"$BUILD/bench/icache_micro"
echo
echo "== bench/merge: icgrid merge of 4 shards of 2.5 x 10^6 records =="
"$BUILD/bench/merge"
echo
echo "== bench/equal_error: icgrid against rpict at equal error, one core each =="
ICGRID=${ICGRID:-$PWD/bin/icgrid} TOOLS=${TOOLS:-$PWD/$BUILD/tools} BUILD=$BUILD bench/equal_error.sh
echo
echo "== bench/pipeline_radiance: the two-pass pipeline against Radiance's shared-ambient mode, doorway walk =="
ICGRID=${ICGRID:-$PWD/bin/icgrid} bench/pipeline_radiance.sh
echo
echo "== bench/breakdown: where a pass-2 frame's time goes (perf) =="
ICGRID=${ICGRID:-$PWD/bin/icgrid} bench/breakdown.sh
echo
echo "== bench/growth: makespan against the walk's length, both modes =="
growth=$(mktemp -d)
ICGRID=${ICGRID:-$PWD/bin/icgrid} bench/growth.sh "$growth"
echo
echo "== bench/predict: the makespan on K = 1 to 200 nodes, from the 240-frame runs and the local Slurm cluster =="
bench/predict.sh "$growth/twopass240" "$growth/singlepass240" "$growth"
echo
echo "== bench/triangles: time per frame against triangles, icgrid against oconv + rpict =="
ICGRID=${ICGRID:-$PWD/bin/icgrid} bench/triangles.sh
echo
echo "== bench/icache: cache vs brute force vs Radiance =="
ICGRID=${ICGRID:-$PWD/bin/icgrid} TOOLS=${TOOLS:-$PWD/$BUILD/tools} bench/icache.sh
echo
echo "== bench/frames: time per frame before and after the steady direct light, and rpict =="
ICGRID=${ICGRID:-$PWD/bin/icgrid} BUILD=$BUILD bench/frames.sh
