#!/usr/bin/env bash
# Quick start 1: set everything up, build, and run the main job (sightline report on its
# built-in default), writing sightline-report/index.html.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
bash "$ROOT/.ci/install-deps.sh"
configure_and_build "$ROOT/build/release" -DSIGHTLINE_BUILD_CLI=ON -DSIGHTLINE_BUILD_TESTS=OFF -DSIGHTLINE_BUILD_BENCH=OFF -DSIGHTLINE_BUILD_EXAMPLES=OFF -- sightline_cli
cd "$ROOT"
"$ROOT/build/release/cli/sightline" report "$@"
echo "open $ROOT/sightline-report/index.html"
