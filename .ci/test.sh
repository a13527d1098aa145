#!/usr/bin/env bash
# Quick start 2: set everything up, build everything (library, command, tests, benchmarks,
# examples) and pass every test.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
bash "$ROOT/.ci/install-deps.sh"
configure_and_build "$ROOT/build/release" -DSIGHTLINE_BUILD_CLI=ON -DSIGHTLINE_BUILD_TESTS=ON -DSIGHTLINE_BUILD_BENCH=ON -DSIGHTLINE_BUILD_EXAMPLES=ON
ctest --test-dir "$ROOT/build/release" --output-on-failure --no-tests=error -j "$JOBS"
