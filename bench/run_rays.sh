#!/usr/bin/env bash
# Ray casting and bumping figures in one run (docs/rays.md quotes its output):
#   1. counts: leaks and double hits per method and kernel, self-hit rates and offsets per
#      bumping policy, error-bound / exact minimal safe offset, smallest resolved gaps;
#   2. costs as ratios measured in the same run: watertight / Möller–Trumbore per test and
#      filtered / double, each from paired passes (ray_bench --sightline_costs), and the BVH
#      first hit (double, filtered) against Embree 3 in robust mode (Google Benchmark).
#
# Usage: bench/run_rays.sh [BUILD_DIR]   (default build-bench, configured Release if needed)
# Environment: RAYS (leak rays per method and kernel, default 2000000), SPAWNS (default
#   500000), OFFSETS (default 3000), GAPS (default 1000), ROUNDS (paired cost rounds,
#   default 401), MIN_TIME (default 0.3).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build-bench}
if [[ ! -f $build/build.ninja && ! -f $build/Makefile ]]; then
  cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSIGHTLINE_BUILD_TESTS=OFF -DSIGHTLINE_BUILD_CLI=OFF -DSIGHTLINE_BUILD_BENCH=ON
fi
cmake --build "$build" --target ray_bench >&2
bench=$build/bench/ray_bench
echo "nproc: $(nproc); compiler: $(${CXX:-c++} --version | head -n 1)"
"$bench" --sightline_measure "--rays=${RAYS:-2000000}" "--spawns=${SPAWNS:-500000}" "--offsets=${OFFSETS:-3000}" "--gaps=${GAPS:-1000}"
echo
"$bench" --sightline_costs "--rounds=${ROUNDS:-401}"
json=$(mktemp)
"$bench" "--benchmark_min_time=${MIN_TIME:-0.3}" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_filter=bvh_first_hit --benchmark_format=json --benchmark_out="$json" --benchmark_out_format=json > /dev/null
/usr/bin/python3 - "$json" <<'PY'
import json, sys
rows = {b["run_name"]: b["cpu_time"] for b in json.load(open(sys.argv[1]))["benchmarks"] if b.get("aggregate_name") == "median"}
def ratio(a, b):
    return f"{rows[a] / rows[b]:.2f}x" if a in rows and b in rows else "n/a"
print("\n### BVH first hit (median CPU time of 3 repetitions, ratios)\n")
print("| comparison | ratio |\n|---|---:|")
print(f"| filtered / double, BVH first hit | {ratio('bvh_first_hit/watertight/filtered', 'bvh_first_hit/watertight/double')} |")
print(f"| BVH first hit double / Embree 3 robust | {ratio('bvh_first_hit/watertight/double', 'bvh_first_hit/embree3-robust/float')} |")
PY
rm -f "$json"
