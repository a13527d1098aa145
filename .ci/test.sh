#!/usr/bin/env bash
# Quick start 2: set everything up, build everything (library, command, tests, benchmarks,
# examples) and pass every test.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
bash "$ROOT/.ci/install-deps.sh"
configure_and_build "$ROOT/build/release"
ctest --test-dir "$ROOT/build/release" --output-on-failure -j "$JOBS"
