#!/usr/bin/env bash
# Runs every predicate benchmark (orient2d, orient3d x every kernel x random / degenerate /
# near-degenerate inputs) in ONE run and prints markdown tables: each kernel's median time
# per call and its ratio to naive double on the same inputs. Quote the ratios, not the
# times: the machines are shared and noisy.
#
# Usage: bench/run_predicates.sh [BUILD_DIR] [extra Google Benchmark / --sightline_* flags]
#   BUILD_DIR  default build-bench at the top of the repository; configured (Release, no
#              tests, no CLI) and built if needed.
# Environment: REPS (repetitions, default 10), MIN_TIME (seconds per repetition, default
#   0.05), MARKDOWN (also write the tables to this file).
# Repetitions are interleaved at random across benchmarks, so that bursts of load on a
# shared machine hit every kernel alike; the table takes each kernel's best repetition
# (pass --sightline_median for the median).
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$top/build-bench}
[[ $# -gt 0 ]] && shift
if [[ ! -f $build/build.ninja && ! -f $build/Makefile ]]; then
  cmake -S "$top" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSIGHTLINE_BUILD_TESTS=OFF -DSIGHTLINE_BUILD_CLI=OFF
fi
cmake --build "$build" --target predicates_bench >&2
args=(--sightline_table
      "--benchmark_repetitions=${REPS:-10}"
      --benchmark_enable_random_interleaving=true
      "--benchmark_min_time=${MIN_TIME:-0.05}"
      --benchmark_color=false)
[[ -n ${MARKDOWN:-} ]] && args+=("--sightline_markdown=$MARKDOWN")
echo "nproc: $(nproc); compiler: $(${CXX:-c++} --version | head -n 1)" >&2
exec "$build/bench/predicates_bench" "${args[@]}" "$@"
