#!/usr/bin/env bash
# Runs the 2D clipping benchmark (sightline's Sutherland–Hodgman under double, float,
# filtered and exact, and the peers Clipper 1, Boost.Geometry and CGAL Epeck Boolean
# operations) on 10^5 small polygons against a convex octagon, in ONE run, and prints the
# markdown tables: time per polygon and ratio to double; area agreement with the exact
# result. Quote the ratios, not the times: the machines are shared and noisy.
#
# Usage: bench/run_clip.sh [BUILD_DIR] [extra Google Benchmark / --sightline_* flags]
#   BUILD_DIR  default build-bench at the top of the repository; configured (Release, no
#              tests, no CLI) and built if needed.
# Environment: POLYGONS (default 100000), REPS (repetitions, default 3), MIN_TIME (seconds
#   per repetition, default 0.01: one pass over all polygons), MARKDOWN (also write the
#   tables to this file).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build-bench}
[[ $# -gt 0 ]] && shift
if [[ ! -f $build/build.ninja && ! -f $build/Makefile ]]; then
  cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSIGHTLINE_BUILD_TESTS=OFF -DSIGHTLINE_BUILD_CLI=OFF
fi
cmake --build "$build" --target clip_bench >&2
args=(--sightline_table
      "--sightline_polygons=${POLYGONS:-100000}"
      "--benchmark_repetitions=${REPS:-3}"
      --benchmark_enable_random_interleaving=true
      "--benchmark_min_time=${MIN_TIME:-0.01}"
      --benchmark_color=false)
[[ -n ${MARKDOWN:-} ]] && args+=("--sightline_markdown=$MARKDOWN")
echo "nproc: $(nproc); compiler: $(${CXX:-c++} --version | head -n 1)" >&2
exec "$build/bench/clip_bench" "${args[@]}" "$@"
