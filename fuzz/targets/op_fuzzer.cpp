// A coverage-guided libFuzzer target for one op of the differential oracle (the op's name
// is compiled in as SIGHTLINE_FUZZ_OP). The bytes become a case: four bytes per coordinate,
// read as an IEEE float (so every kernel sees the same geometry); non-finite floats become 0.
//
// Exact-kernel invariants are assertions: Op::check_invariants aborts when the filtered
// kernel disagrees with exact GMP arithmetic (a bug in sightline). Disagreements of float
// and double are expected and only counted.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <sightline/fuzz/engine/op.hpp>

#ifndef SIGHTLINE_FUZZ_OP
#error "compile with -DSIGHTLINE_FUZZ_OP=\"op name\""
#endif

namespace {
std::uint64_t g_runs = 0, g_inexact_disagreements = 0;

void report() {
  std::fprintf(stderr, "sightline %s fuzzer: %llu cases, %llu inexact-kernel disagreements (expected, counted)\n",
               SIGHTLINE_FUZZ_OP, static_cast<unsigned long long>(g_runs),
               static_cast<unsigned long long>(g_inexact_disagreements));
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::atexit(report);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const sightline::Op& op = sightline::find_op(SIGHTLINE_FUZZ_OP);
  const std::size_t n = op.case_size();
  if (size < 4 * n) return 0;
  std::vector<double> c(n);
  for (std::size_t i = 0; i < n; ++i) {
    float f;
    std::memcpy(&f, data + 4 * i, 4);
    c[i] = std::isfinite(f) ? static_cast<double>(f) : 0.0;
  }
  ++g_runs;
  g_inexact_disagreements += static_cast<std::uint64_t>(op.check_invariants(c.data()));
  return 0;
}
