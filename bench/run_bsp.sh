#!/usr/bin/env bash
# BSP trees and depth sorts, measured in one go (docs/bsp.md quotes its output):
#   1. fragments per input polygon per split heuristic (bsp_bench --sightline_fragments);
#   2. speed of BSP build + order and of Newell's sort per kernel (Google Benchmark; quote
#      the ratios to double, not the times);
#   3. misordered samples per method and kernel: sightline fuzz campaigns of the ops
#      bsp_order, depth_sort and painter on random, cyclic and interpenetrating scenes.
# Usage: bench/run_bsp.sh [BUILD_DIR]   (a build with SIGHTLINE_BUILD_BENCH and _CLI on)
# Environment: CASES (cases per campaign, default 600), MIN_TIME (default 0.2).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build/release}
cmake --build "$build" --target bsp_bench sightline_cli >&2
echo "## Fragments per input polygon"
"$build/bench/bsp_bench" --sightline_fragments
echo
echo "## Speed"
"$build/bench/bsp_bench" "--benchmark_min_time=${MIN_TIME:-0.2}" --benchmark_color=false
echo
echo "## Failure rates (cases with at least one failing sample), per op, kernel and family"
out=$(mktemp -d)
for op in bsp_order depth_sort painter; do
  "$build/cli/sightline" fuzz --op "$op" --cases "${CASES:-600}" --kernel float,double,filtered,exact --no-shrink \
    --out "$out/$op" | grep -v '^  ' || true
done
rm -rf "$out"
