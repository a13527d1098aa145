// A coverage-guided libFuzzer target for one op of the differential oracle. One program
// serves every op: it is installed once per op as <op>_fuzzer (fuzz/build.sh), and the op
// is the program's name without the suffix. With SIGHTLINE_FUZZ_LIST_OPS=1 in the
// environment it prints the registry's op names, one a line, and exits (build.sh's list).
//
// The bytes become a case: four bytes per coordinate, read as an IEEE float (so every
// kernel sees the same geometry); non-finite floats become 0.
//
// Exact-kernel invariants are assertions: Op::check_invariants (SpecOp's, from the op's
// spec: docs/engine.md) aborts when a kernel whose answers must equal the reference's
// disagrees, or when the op's independent check of the exact kernel fails (a bug in
// sightline). Disagreements of the inexact kernels are expected and only counted.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <sightline/fuzz/engine/op.hpp>
#include <sightline/predicates/error.hpp>

namespace {
const sightline::Op* g_op = nullptr;
std::uint64_t g_runs = 0, g_inexact_disagreements = 0;

void report() {
  std::fprintf(stderr, "sightline %s fuzzer: %llu cases, %llu inexact-kernel disagreements (expected, counted)\n",
               g_op->name().c_str(), static_cast<unsigned long long>(g_runs),
               static_cast<unsigned long long>(g_inexact_disagreements));
}

// "path/to/clip2d_fuzzer" -> "clip2d"; empty when the name does not end in _fuzzer.
std::string op_of_program(const char* argv0) {
  std::string name = argv0;
  if (const auto slash = name.rfind('/'); slash != std::string::npos) name.erase(0, slash + 1);
  const std::string suffix = "_fuzzer";
  if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return {};
  return name.substr(0, name.size() - suffix.size());
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  if (const char* list = std::getenv("SIGHTLINE_FUZZ_LIST_OPS"); list && std::string(list) == "1") {
    for (const auto& op : sightline::ops()) std::printf("%s\n", op->name().c_str());
    std::exit(0);
  }
  const std::string op = *argc > 0 ? op_of_program((*argv)[0]) : std::string();
  try {
    g_op = &sightline::find_op(op);
  } catch (const sightline::Error& e) {
    std::fprintf(stderr, "run this program as <op>_fuzzer (fuzz/build.sh links one per op to sightline-op-fuzz): %s\n", e.what());
    std::exit(2);
  }
  std::atexit(report);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::size_t n = g_op->case_size();
  if (size < 4 * n) return 0;
  std::vector<double> c(n);
  for (std::size_t i = 0; i < n; ++i) {
    float f;
    std::memcpy(&f, data + 4 * i, 4);
    c[i] = std::isfinite(f) ? static_cast<double>(f) : 0.0;
  }
  ++g_runs;
  g_inexact_disagreements += static_cast<std::uint64_t>(g_op->check_invariants(c.data()));
  return 0;
}
