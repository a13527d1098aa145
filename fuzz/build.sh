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
# Line tables only: sanitizer reports keep file:line, and the build (CGAL-heavy translation units,
# about a hundred linked programs) stays short; lld links the sanitized programs.
export CXXFLAGS="${CXXFLAGS:--O1 -gline-tables-only -fsanitize=address,undefined -fno-sanitize-recover=undefined -fsanitize=fuzzer-no-link}"
export LIB_FUZZING_ENGINE="${LIB_FUZZING_ENGINE:--fsanitize=fuzzer}"
export OUT="${OUT:-$ROOT/build/fuzzers/out}"
mkdir -p "$OUT"
cmake -S "$ROOT" -B "$ROOT/build/fuzzers/build" -G Ninja -DCMAKE_BUILD_TYPE=None \
  -DCMAKE_CXX_COMPILER="$CXX" -DCMAKE_CXX_FLAGS="$CXXFLAGS" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined -fuse-ld=lld" \
  -DSIGHTLINE_FUZZERS=ON -DSIGHTLINE_FUZZING_ENGINE="$LIB_FUZZING_ENGINE" \
  -DSIGHTLINE_BUILD_TESTS="${SIGHTLINE_FUZZ_WITH_TESTS:-OFF}" -DSIGHTLINE_BUILD_CLI="${SIGHTLINE_FUZZ_WITH_TESTS:-OFF}" \
  -DSIGHTLINE_BUILD_BENCH=OFF -DSIGHTLINE_BUILD_EXAMPLES=OFF -DSIGHTLINE_BUILD_PEERS=OFF
# With the CLI, tests, benchmarks and examples off, this builds the engine and the fuzzers. The
# peer subjects (other libraries, built as their users ship them) and their tests are left to the
# release tree.
cmake --build "$ROOT/build/fuzzers/build" -j "${JOBS:-$(nproc)}"
# One name per op of the registry: <op>_fuzzer is a hard link to sightline-op-fuzz, which picks its
# op from its own name.
rm -f "$OUT"/*_fuzzer
for op in $(SIGHTLINE_FUZZ_LIST_OPS=1 "$OUT/sightline-op-fuzz"); do
  ln -f "$OUT/sightline-op-fuzz" "$OUT/${op}_fuzzer"
done
ls "$OUT"
