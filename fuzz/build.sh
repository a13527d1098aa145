#!/usr/bin/env bash
# Builds every libFuzzer target, following OSS-Fuzz conventions:
#   $CXX               compiler (default clang++)
#   $CXXFLAGS          compile flags, sanitizers included (default ASan + UBSan)
#   $LIB_FUZZING_ENGINE link flags of the fuzzing engine (default -fsanitize=fuzzer)
#   $OUT               where the *_fuzzer binaries go (default build/fuzzers/out)
#   $SIGHTLINE_FUZZ_WITH_TESTS  ON to build the command and the tests too, in the same sanitized
#                      tree (CI runs the tests under ASan + UBSan from it: one build, not two)
# The seed corpora are fuzz/corpus/<op>/; OSS-Fuzz packs them as <op>_fuzzer_seed_corpus.zip.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export CXX="${CXX:-clang++}"
export CXXFLAGS="${CXXFLAGS:--O1 -g -fsanitize=address,undefined -fno-sanitize-recover=undefined -fsanitize=fuzzer-no-link}"
export LIB_FUZZING_ENGINE="${LIB_FUZZING_ENGINE:--fsanitize=fuzzer}"
export OUT="${OUT:-$ROOT/build/fuzzers/out}"
mkdir -p "$OUT"
cmake -S "$ROOT" -B "$ROOT/build/fuzzers/build" -G Ninja -DCMAKE_BUILD_TYPE=None \
  -DCMAKE_CXX_COMPILER="$CXX" -DCMAKE_CXX_FLAGS="$CXXFLAGS" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DSIGHTLINE_FUZZERS=ON -DSIGHTLINE_FUZZING_ENGINE="$LIB_FUZZING_ENGINE" \
  -DSIGHTLINE_BUILD_TESTS="${SIGHTLINE_FUZZ_WITH_TESTS:-OFF}" -DSIGHTLINE_BUILD_CLI="${SIGHTLINE_FUZZ_WITH_TESTS:-OFF}" \
  -DSIGHTLINE_BUILD_BENCH=OFF -DSIGHTLINE_BUILD_EXAMPLES=OFF
# With the CLI, tests, benchmarks and examples off, this builds the engine and the fuzzers.
cmake --build "$ROOT/build/fuzzers/build" -j "${JOBS:-$(nproc)}"
# One name per op of the registry: <op>_fuzzer is a hard link to sightline-op-fuzz, which picks its
# op from its own name.
rm -f "$OUT"/*_fuzzer
for op in $(SIGHTLINE_FUZZ_LIST_OPS=1 "$OUT/sightline-op-fuzz"); do
  ln -f "$OUT/sightline-op-fuzz" "$OUT/${op}_fuzzer"
done
ls "$OUT"
